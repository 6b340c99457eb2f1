#pragma once
// Whether a rename into place may replace what is at a destination path. rename(2) swaps
// the directory entry whatever it names: run as root, an atomic save to /dev/null would
// replace the device node with a regular file, and one to a FIFO or a socket would silently
// unlink them. So every rename-into-place writer (AtomicFileSink, atomic_write) asks first,
// before it creates its temporary, and again just before the rename (what lies between the
// two checks and the rename is a window the file system cannot close; both checks narrow
// it to the rename's own instant).
//
// The path is followed through symbolic links (stat, not lstat): a link to a device or a
// folder is refused like the device or the folder; a link to a regular file is accepted,
// and the rename then replaces the link itself with the new file (its target is left as it
// was). Thread role: any; blocking (one stat); no allocation.

namespace terrastat::hal {

// nullptr when `path` may be replaced: nothing is there (ENOENT, also a dangling link), it
// is a regular file, or stat fails for another reason (the writer's own calls then fail
// with that reason). Otherwise what is there, as a phrase for messages ("a directory",
// "a character device", "a block device", "a FIFO", "a socket", "a symbolic link loop",
// "an unknown kind of file"): static storage.
const char* non_regular_destination(const char* path) noexcept;

}  // namespace terrastat::hal
