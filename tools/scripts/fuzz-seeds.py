#!/usr/bin/env python3
"""Builds the libFuzzer seed corpora from the real captures (../shared/data) at run time,
so no capture is ever committed: tools/scripts/fuzz-seeds.py DATA_DIR REPO_DIR OUT_DIR.

One folder per fuzz target. ins_fuzz's first input byte selects its write size, so its
seeds get that byte prepended; the file-format targets take the file as it is. Velodyne
seeds are single UDP payloads cut out of the pcaps (data and position packets); NovAtel
seeds are 4 KiB slices of the byte streams; calibration and config seeds are whole files. Missing inputs are skipped."""
import glob
import os
import struct
import sys


def udp_payloads(path, limit):
    """UDP payloads of a classic little-endian Ethernet pcap (IPv4, no options check)."""
    with open(path, 'rb') as f:
        data = f.read()
    if data[:4] != b'\xd4\xc3\xb2\xa1':
        return
    at, n = 24, 0
    while at + 16 <= len(data) and n < limit:
        incl = struct.unpack_from('<I', data, at + 8)[0]
        pkt = data[at + 16:at + 16 + incl]
        at += 16 + incl
        if len(pkt) < 42 or pkt[12:14] != b'\x08\x00' or pkt[23] != 17:
            continue
        ihl = (pkt[14] & 0x0F) * 4
        payload = pkt[14 + ihl + 8:]
        if len(payload) in (1206, 512):
            n += 1
            yield payload


def write(out, name, blob):
    os.makedirs(out, exist_ok=True)
    with open(os.path.join(out, name), 'wb') as f:
        f.write(blob)


def main():
    data, repo, out = sys.argv[1:4]
    vel = os.path.join(data, 'velodyne')
    for i, pcap in enumerate(sorted(glob.glob(os.path.join(vel, '**', '*.pcap'), recursive=True))):
        for j, p in enumerate(udp_payloads(pcap, 40)):
            if j % 4 == 0 or len(p) == 512:
                write(os.path.join(out, 'velodyne_fuzz'), f'{i}-{j}', p)
    for f in sorted(glob.glob(os.path.join(vel, '**', '*.xml'), recursive=True) +
                    glob.glob(os.path.join(vel, '**', '*.yaml'), recursive=True)):
        with open(f, 'rb') as h:
            write(os.path.join(out, 'calibration_fuzz'), os.path.basename(f), h.read())
    nov = os.path.join(data, 'novatel')
    for f in sorted(glob.glob(os.path.join(nov, '*.gps')) + glob.glob(os.path.join(nov, '*.bin')) +
                    glob.glob(os.path.join(nov, '*.txt'))):
        with open(f, 'rb') as h:
            blob = h.read()
        for k in range(0, min(len(blob), 16 * 4096), 4096):
            write(os.path.join(out, 'ins_fuzz'), f'{os.path.basename(f)}-{k}',
                  bytes([k // 4096 % 97]) + blob[k:k + 4096])
    for f in sorted(glob.glob(os.path.join(repo, 'config', '*.toml'))):
        with open(f, 'rb') as h:
            write(os.path.join(out, 'config_fuzz'), os.path.basename(f), h.read())
    # Map files and a sequence made by the release build (made by fuzz.sh), if present.
    for name, target in (('terrain.tstat', 'map_file_fuzz'),
                         ('traversability.tstat', 'map_file_fuzz'),
                         ('seed.tsq', 'sequence_fuzz')):
        f = os.path.join(out, 'made', name)
        if os.path.exists(f):
            with open(f, 'rb') as h:
                write(os.path.join(out, target), name, h.read())
    for t in ('can_ins_fuzz', 'audit_log_fuzz', 'map_file_fuzz', 'sequence_fuzz'):
        os.makedirs(os.path.join(out, t), exist_ok=True)


if __name__ == '__main__':
    main()
