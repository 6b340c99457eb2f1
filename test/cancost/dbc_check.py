#!/usr/bin/env python3
"""The encoder against the DBC through an independent consumer (python3-canmatrix).

Loads core/cancost/terrastat_cost.dbc with canmatrix, checks that every signal position in
core/cancost/wire/layout.hpp (layout.csv, dumped by cancost_dbc_fixture) is the DBC's, then
decodes the candump log the CostTransmitter wrote and checks that every signal equals the
value the fixture computed from the encoder's inputs. E2E CRCs, alive counters, the commit's
cell-frame count and region CRC are recomputed here with this file's own code.

Usage: dbc_check.py DBC DIR [--mutate]   (--mutate: corrupt one expected cell; must fail)
Exit 0 pass, 1 fail, 77 skipped (canmatrix not installed), 2 usage.
"""
import collections
import csv
import sys

try:
    import warnings
    warnings.filterwarnings("ignore")
    import canmatrix.formats  # noqa: E402
except ImportError:
    print("SKIP: python3-canmatrix is not installed (apt-get install python3-canmatrix)")
    sys.exit(77)


def crc8_j1850(data, reg):
    for b in data:
        reg ^= b
        for _ in range(8):
            reg = ((reg << 1) ^ 0x1D) & 0xFF if reg & 0x80 else (reg << 1) & 0xFF
    return reg


def crc16_ccitt(data, reg=0xFFFF):
    for b in data:
        reg ^= b << 8
        for _ in range(8):
            reg = ((reg << 1) ^ 0x1021) & 0xFFFF if reg & 0x8000 else (reg << 1) & 0xFFFF
    return reg


def e2e_ok(data, data_id, fd):
    idb = bytes([data_id & 0xFF, data_id >> 8])
    if fd:
        crc = crc16_ccitt(idb, crc16_ccitt(data[2:]))
        return data[0] | (data[1] << 8) == crc, data[2], 256
    crc = crc8_j1850(data[1:], crc8_j1850(idb, 0))
    return data[0] == crc and (data[1] & 0xF) < 15, data[1] & 0xF, 15


def parse_log(path):
    out = []
    with open(path) as f:
        for line in f:
            stamp, iface, frame = line.split()
            can_id, _, rest = frame.partition("#")
            fd = rest.startswith("#")
            payload = bytes.fromhex(rest[2:] if fd else rest)
            out.append((int(can_id, 16), len(can_id) == 8, fd, payload))
    return out


def main():
    args = [a for a in sys.argv[1:] if not a.startswith("--")]
    mutate = "--mutate" in sys.argv
    if len(args) != 2:
        print(__doc__)
        return 2
    dbc, d = args
    db = canmatrix.formats.loadp_flat(dbc)
    failures = []

    def fail(msg):
        if len(failures) < 20:
            print("FAIL:", msg)
        failures.append(msg)

    # 1. Layout: every position of layout.hpp is the DBC's, and the DBC has no signal the
    # code does not know (besides the E2E header).
    known = collections.defaultdict(set)
    with open(f"{d}/layout.csv") as f:
        for msg, sig, start, length, signed, factor, mux in csv.reader(f):
            frame = db.frame_by_name(msg)
            s = frame.signal_by_name(sig) if frame else None
            if s is None:
                fail(f"{msg}.{sig} is not in the DBC")
                continue
            known[msg].add(sig)
            got = (s.start_bit, s.size, s.is_signed, s.is_little_endian)
            want = (int(start), int(length), signed == "1", True)
            if got != want:
                fail(f"{msg}.{sig}: DBC {got}, code {want}")
            if abs(float(s.factor) - float(factor)) > 1e-12 * float(factor):
                fail(f"{msg}.{sig}: factor DBC {s.factor}, code {factor}")
            if int(mux) >= 0 and s.mux_val != int(mux):
                fail(f"{msg}.{sig}: multiplexer value DBC {s.mux_val}, code {mux}")
    with open(f"{d}/capacity.txt") as f:
        capacity = int(f.read())
    if int(db.attributes.get("TsMaxRegionCells", -1)) != capacity:
        fail(f"TsMaxRegionCells: DBC {db.attributes.get('TsMaxRegionCells')}, receiver {capacity}")
    fd_layout = any(m.endswith("Fd") for m in known)
    for frame in db.frames:
        if frame.name.endswith("Fd") != fd_layout:
            continue
        for s in frame.signals:
            if not s.name.startswith("E2E_") and s.name not in known[frame.name]:
                fail(f"{frame.name}.{s.name} is in the DBC but not in layout.hpp")

    # 2. Expected values from the encoder's inputs.
    exp_hdr = collections.defaultdict(dict)
    exp_sta = collections.defaultdict(dict)
    exp_cells = collections.defaultdict(dict)
    for name, table in (("header", exp_hdr), ("status", exp_sta)):
        with open(f"{d}/expected_{name}.csv") as f:
            for seq, sig, value in csv.reader(f):
                table[int(seq)][sig] = float(value)
    with open(f"{d}/expected_cells.csv") as f:
        for seq, k, code in csv.reader(f):
            exp_cells[int(seq)][int(k)] = int(code)

    # 3. Decode the log.
    by_id = {f.arbitration_id.id: f for f in db.frames}
    last_counter = {}
    region = {}
    cell_frames = collections.Counter()
    nx = ny = None
    checked = collections.Counter()
    for n, (can_id, ext, fd, data) in enumerate(parse_log(f"{d}/frames.log")):
        frame = by_id.get(can_id)
        if frame is None or ext or fd != frame.is_fd or len(data) != frame.size:
            fail(f"line {n}: frame {can_id:x} does not match the DBC")
            continue
        ok, counter, modulo = e2e_ok(data, int(frame.attributes["TsE2EDataId"]), fd)
        if not ok:
            fail(f"line {n}: E2E check failed")
        if can_id in last_counter and counter != (last_counter[can_id] + 1) % modulo:
            fail(f"line {n}: alive counter {counter} after {last_counter[can_id]}")
        last_counter[can_id] = counter
        sig = {k: v for k, v in frame.decode(bytes(data)).items()}
        phys = {k: float(v.phys_value) for k, v in sig.items()}
        kind = frame.name.replace("Fd", "")
        seq = int(phys["Seq"])
        if kind == "TsCostStatus":
            for k, want in exp_sta[seq].items():
                checked[k] += 1
                if phys[k] != want:
                    fail(f"line {n}: status {k} = {phys[k]}, input says {want}")
        elif kind == "TsCostHeader":
            for k, v in phys.items():
                if k in exp_hdr[seq]:
                    checked[k] += 1
                    # One LSB for the origin (the fixture rounds the turned corner on its
                    # own path); half an LSB (rounding of the decoded decimal) elsewhere.
                    lsb = float(sig[k].signal.factor)
                    tol = lsb * (1.0001 if k.startswith("Origin") else 0.5)
                    if abs(v - exp_hdr[seq][k]) > tol:
                        fail(f"line {n}: header {k} = {v}, input says {exp_hdr[seq][k]}")
            if "CellsX" in phys:
                nx = int(phys["CellsX"])
            if "CellsY" in phys:
                ny = int(phys["CellsY"])
        elif kind == "TsCostCells":
            per = len([s for s in frame.signals if s.name.startswith("Cell")])
            block = int(phys["BlockIndex"])
            cell_frames[seq] += 1
            if mutate:  # negative control: one expected code of the first cell frame changed
                exp_cells[seq][block * per] = (exp_cells[seq][block * per] + 1) % 16
                mutate = False
            for c in range(per):
                k = block * per + c
                code = int(phys[f"Cell{c}"])
                checked["Cell"] += 1
                if k < nx * ny:
                    region[k] = code
                    if code != exp_cells[seq][k]:
                        fail(f"line {n}: cell {k} = {code}, input says {exp_cells[seq][k]}")
                elif code != 15:
                    fail(f"line {n}: padding cell {k} = {code}, not unknown")
        else:
            checked["Commit"] += 1
            if int(phys["CellFrames"]) != cell_frames[seq]:
                fail(f"line {n}: commit counts {phys['CellFrames']}, log has {cell_frames[seq]}")
            packed = bytes(
                (region.get(k, 15) & 0xF) | ((region.get(k + 1, 15) & 0xF) << 4 if k + 1 < nx * ny else 0)
                for k in range(0, nx * ny, 2))
            if int(phys["RegionCrc"]) != crc16_ccitt(packed):
                fail(f"line {n}: region CRC differs from the region rebuilt here")
            if (phys["Truncated"] == 1) != (phys["PendingBlocks"] > 0):
                fail(f"line {n}: Truncated and PendingBlocks disagree")
    print("checked:", dict(checked))
    if checked["Cell"] == 0 or checked["Commit"] == 0 or checked["OriginX"] == 0:
        fail("the log carried no cells, commits or headers")
    print(f"{len(failures)} failure(s)")
    return 1 if failures else 0


if __name__ == "__main__":
    sys.exit(main())
