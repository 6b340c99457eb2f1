# Link hardening for every binary of the project (executables and shared objects):
# -z now resolves every symbol at load time, so no first call on a real-time path ever
# runs the dynamic linker (a lazy binding takes a lock and touches pages that mlockall
# may not have seen); -z relro then maps the relocated GOT read-only. test/sched checks
# the result with readelf (and that a binary linked without them fails the check).
add_link_options(LINKER:-z,now LINKER:-z,relro)
