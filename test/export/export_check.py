#!/usr/bin/env python3
"""Round trips of `terrastat export` (docs/export.md) through independent readers.

usage: export_check.py TERRASTAT EXPORT_DUMP MAPDIR WORKDIR PART [--mutate value|origin]

PART `maps` makes a short simulated drive and its maps (`terrastat simulate` + `replay`) in
MAPDIR (the ctest fixture the other parts share). The other parts export the terrain and
the traversability map found there into WORKDIR and compare every exported file with the
same map loaded through the library (EXPORT_DUMP prints it from load_terrain_map /
load_trav_map):

  points   CSV (Python's csv module), PCD and PLY (headers and binary records parsed here
           with struct): the same set of known cells, every value equal — exactly in CSV
           (17 significant digits round-trip a double), exactly after rounding the reference
           to float32 in PCD/PLY (the writer's type; Python's float32 packing rounds to
           nearest, as the C++ cast does).
  geotiff  gdalinfo -json (size, geotransform = origin and cell size, band names, NaN nodata,
           a local engineering CRS) and gdal_translate to raw float32 (every pixel: the
           known cells' values, NaN for every unknown cell).
  cli      bad inputs and outputs: exit 1 with the reason, the existing outputs unchanged,
           no temporary left; usage errors exit 2.

--mutate changes the reference (one value by 1 mm / 0.001, or every cell shifted by one
column, i.e. a wrong origin): the comparison must then fail. In that mode the exit status
is 0 when the mismatch was caught, 1 when it was not (a negative control).
Exit 0 pass, 1 fail, 77 skip (GeoTIFF reader absent). In a cross build the environment
variable TERRASTAT_TEST_EMULATOR (program and options separated by |) runs the binaries.
"""
import csv
import json
import math
import os
import resource
import shutil
import struct
import subprocess
import sys

CONFIDENCE = 0.95  # terrastat export's default (TravConfig::confidence)
TERRAIN_COLUMNS = ["mean_z_m", "sigma_m", "returns", "sum_w"]
TRAV_COLUMNS = ["p_obstacle", "sigma_m", "visits", "cost", "trinary"]


class Mismatch(Exception):
    pass


def f32(v):
    return struct.unpack("<f", struct.pack("<f", v))[0]


def same(a, b):
    return (math.isnan(a) and math.isnan(b)) or a == b


EMULATOR = [a for a in os.environ.get("TERRASTAT_TEST_EMULATOR", "").split("|") if a]
BINARIES = set()  # our own binaries, which need the emulator in a cross build


def run(args, **kw):
    if args[0] in BINARIES:
        args = EMULATOR + args
    return subprocess.run(args, capture_output=True, text=True, check=False, **kw)


def map_paths(mapdir):
    return [os.path.join(mapdir, "maps", n) for n in ("terrain.tstat", "traversability.tstat")]


def make_maps(terrastat, mapdir):
    if os.path.isdir(mapdir):
        shutil.rmtree(mapdir)
    os.makedirs(mapdir)
    seq = os.path.join(mapdir, "drive.tsq")
    for args in ([terrastat, "simulate", "--length", "3", "--out", seq, "--quiet"],
                 [terrastat, "replay", seq, "--out", os.path.join(mapdir, "maps"), "--quiet"]):
        p = run(args)
        if p.returncode != 0:
            sys.exit(f"export_check: {' '.join(args)} failed: {p.stderr}")
    print(f"export_check: maps made in {mapdir}")


def load_reference(dump, path, mutation):
    """The map through the library: grid and {(gx, gy): [column values]}."""
    p = run([dump, path])
    if p.returncode != 0:
        sys.exit(f"export_check: export_dump {path}: {p.stderr}")
    grid, cells = None, {}
    for line in p.stdout.splitlines():
        f = line.split()
        if f[0] == "grid":
            grid = {"kind": f[1], "ox": int(f[2]), "oy": int(f[3]), "nx": int(f[4]),
                    "ny": int(f[5]), "res": float(f[6])}
        else:
            v = [float(x) for x in f[3:]]
            if grid["kind"] == "traversability":
                tau = v[0]
                # The trinary rule (core/trav/grid/trav_cell.hpp) on float32 P(O) and P(T) = 1 - τ.
                tri = 2.0 if f32(tau) >= CONFIDENCE else (1.0 if f32(1.0 - tau) >= CONFIDENCE
                                                          else 0.0)
                v = [tau, v[1], v[2], tau, tri]
            cells[(int(f[1]), int(f[2]))] = v
    if not cells:
        sys.exit(f"export_check: {path} has no known cell; the drive is too short")
    if mutation == "value":
        key = sorted(cells)[len(cells) // 2]
        cells[key][0] += 1e-3
    elif mutation == "origin":
        grid["ox"] += 1
        cells = {(x + 1, y): v for (x, y), v in cells.items()}
    return grid, cells


def columns_of(grid):
    return TERRAIN_COLUMNS if grid["kind"] == "terrain" else TRAV_COLUMNS


def centre(g, res):
    return (g + 0.5) * res


def check_csv(path, grid, cells):
    with open(path, newline="") as f:
        rows = list(csv.reader(f))
    want = ["x_m", "y_m", "cell_x", "cell_y"] + columns_of(grid)
    if rows[0] != want:
        raise Mismatch(f"{path}: header {rows[0]}, expected {want}")
    seen = set()
    for row in rows[1:]:
        key = (int(row[2]), int(row[3]))
        if key not in cells:
            raise Mismatch(f"{path}: cell {key} is not a known cell of the map")
        seen.add(key)
        if float(row[0]) != centre(key[0], grid["res"]) or \
                float(row[1]) != centre(key[1], grid["res"]):
            raise Mismatch(f"{path}: cell {key} centre {row[0]},{row[1]}")
        for name, text, ref in zip(columns_of(grid), row[4:], cells[key]):
            if not same(float(text), ref):
                raise Mismatch(f"{path}: cell {key} {name} = {text}, the map has {ref!r}")
    if seen != set(cells):
        raise Mismatch(f"{path}: {len(seen)} cells, the map has {len(cells)} known")


def check_points(path, fields, records, grid, cells):
    want = ["x", "y", "z"] + columns_of(grid)
    if fields != want:
        raise Mismatch(f"{path}: fields {fields}, expected {want}")
    if len(records) != len(cells):
        raise Mismatch(f"{path}: {len(records)} points, the map has {len(cells)} known cells")
    res = grid["res"]
    seen = set()
    for p in records:
        key = (math.floor(p[0] / res), math.floor(p[1] / res))
        if key not in cells or key in seen:
            raise Mismatch(f"{path}: point at {p[0]},{p[1]} is not a known cell (or repeated)")
        seen.add(key)
        ref = cells[key]
        z = ref[0] if grid["kind"] == "terrain" else 0.0
        want_v = [centre(key[0], res), centre(key[1], res), z] + ref
        for name, got, r in zip(fields, p, want_v):
            if not same(got, f32(r)):
                raise Mismatch(f"{path}: cell {key} {name} = {got!r}, the map has {r!r}")


def read_pcd(path):
    with open(path, "rb") as f:
        data = f.read()
    header, pos = {}, 0
    while True:
        end = data.index(b"\n", pos)
        line = data[pos:end].decode("ascii")
        pos = end + 1
        if line.startswith("#"):
            continue
        key, _, rest = line.partition(" ")
        header[key] = rest.split()
        if key == "DATA":
            break
    fields = header["FIELDS"]
    n = int(header["POINTS"][0])
    if header["DATA"] != ["binary"] or header["VERSION"] != ["0.7"] or \
            set(header["SIZE"]) != {"4"} or set(header["TYPE"]) != {"F"} or \
            set(header["COUNT"]) != {"1"} or int(header["WIDTH"][0]) * int(
                header["HEIGHT"][0]) != n:
        raise Mismatch(f"{path}: unexpected PCD header {header}")
    rec = struct.Struct("<" + "f" * len(fields))
    if len(data) - pos != n * rec.size:
        raise Mismatch(f"{path}: {len(data) - pos} data bytes for {n} points")
    return fields, [rec.unpack_from(data, pos + i * rec.size) for i in range(n)]


def read_ply(path):
    with open(path, "rb") as f:
        data = f.read()
    end = data.index(b"end_header\n") + len(b"end_header\n")
    lines = data[:end].decode("ascii").splitlines()
    if lines[0] != "ply" or lines[1] != "format binary_little_endian 1.0":
        raise Mismatch(f"{path}: not a binary little-endian PLY")
    n, fields = None, []
    for line in lines[2:]:
        f = line.split()
        if f[0] == "element":
            if f[1] != "vertex" or n is not None:
                raise Mismatch(f"{path}: unexpected element {line}")
            n = int(f[2])
        elif f[0] == "property":
            if f[1] != "float":
                raise Mismatch(f"{path}: property {line} is not float32")
            fields.append(f[2])
    rec = struct.Struct("<" + "f" * len(fields))
    if len(data) - end != n * rec.size:
        raise Mismatch(f"{path}: {len(data) - end} data bytes for {n} vertices")
    return fields, [rec.unpack_from(data, end + i * rec.size) for i in range(n)]


def export(terrastat, path, prefix, fmt):
    p = run([terrastat, "export", path, "--out", prefix, "--format", fmt, "--quiet"])
    if p.returncode != 0:
        sys.exit(f"export_check: export {path} failed ({p.returncode}): {p.stderr}")


def part_points(terrastat, dump, work, maps, mutation):
    for path in maps:
        grid, cells = load_reference(dump, path, mutation)
        prefix = os.path.join(work, grid["kind"])
        export(terrastat, path, prefix, "csv,pcd,ply")
        check_csv(prefix + ".csv", grid, cells)
        check_points(prefix + ".pcd", *read_pcd(prefix + ".pcd"), grid, cells)
        check_points(prefix + ".ply", *read_ply(prefix + ".ply"), grid, cells)
        print(f"export_check: {grid['kind']}: {len(cells)} cells equal in CSV, PCD, PLY")


def part_geotiff(terrastat, dump, work, maps, mutation):
    if not shutil.which("gdalinfo") or not shutil.which("gdal_translate"):
        print("export_check: gdalinfo not installed (gdal-bin); skipped")
        sys.exit(77)
    for path in maps:
        grid, cells = load_reference(dump, path, mutation)
        tif = os.path.join(work, grid["kind"])
        export(terrastat, path, tif, "tif")
        tif += ".tif"
        p = run(["gdalinfo", "-json", tif])
        if p.returncode != 0:
            raise Mismatch(f"gdalinfo {tif}: {p.stderr}")
        info = json.loads(p.stdout)
        res, nx, ny = grid["res"], grid["nx"], grid["ny"]
        gt = [grid["ox"] * res, res, 0.0, (grid["oy"] + ny) * res, 0.0, -res]
        if info["size"] != [nx, ny] or info["geoTransform"] != gt:
            raise Mismatch(f"{tif}: size {info['size']} geotransform {info['geoTransform']}, "
                           f"expected {[nx, ny]} {gt}")
        wkt = info["coordinateSystem"]["wkt"]
        if not (wkt.startswith("ENGCRS") or wkt.startswith("LOCAL_CS")) or "metre" not in wkt:
            raise Mismatch(f"{tif}: CRS is not a local metric one: {wkt[:80]}")
        names = [b.get("description") for b in info["bands"]]
        if names != columns_of(grid):
            raise Mismatch(f"{tif}: bands {names}")
        if not all(math.isnan(float(b.get("noDataValue", 0))) for b in info["bands"]):
            raise Mismatch(f"{tif}: nodata is not NaN on every band")
        # Every pixel, decoded by GDAL into raw band-sequential float32 (ENVI).
        raw = tif[:-4] + ".raw"
        p = run(["gdal_translate", "-q", "-of", "ENVI", tif, raw])
        if p.returncode != 0:
            raise Mismatch(f"gdal_translate {tif}: {p.stderr}")
        with open(raw, "rb") as f:
            data = f.read()
        nb = len(names)
        if len(data) != 4 * nx * ny * nb:
            raise Mismatch(f"{tif}: GDAL decoded {len(data)} bytes for {nb} bands")
        bands = [struct.unpack_from(f"<{nx * ny}f", data, 4 * nx * ny * b) for b in range(nb)]
        unknown = 0
        for line in range(ny):
            gy = grid["oy"] + ny - 1 - line  # raster row 0 is the map's northernmost row
            for px in range(nx):
                key = (grid["ox"] + px, gy)
                ref = cells.get(key)
                unknown += ref is None
                for b in range(nb):
                    got = bands[b][line * nx + px]
                    want = math.nan if ref is None else f32(ref[b])
                    if not same(got, want):
                        raise Mismatch(f"{tif}: cell {key} band {names[b]} = {got!r}, the "
                                       f"map has {want!r}")
        print(f"export_check: {grid['kind']}: GeoTIFF georeference and all "
              f"{nx * ny} pixels equal ({unknown} nodata)")


def listing(d):
    return {n: open(os.path.join(d, n), "rb").read() for n in sorted(os.listdir(d))
            if os.path.isfile(os.path.join(d, n))}


def expect(terrastat, args, code, message, out_dir, preexec=None):
    before = listing(out_dir)
    p = run([terrastat, "export"] + args, preexec_fn=preexec)
    after = listing(out_dir)
    if p.returncode != code or message not in p.stderr:
        raise Mismatch(f"export {args}: exit {p.returncode}, stderr {p.stderr!r}; expected "
                       f"{code} and {message!r}")
    if before != after:
        raise Mismatch(f"export {args}: the output folder changed: {sorted(after)}")
    if code == 2 and p.stdout:
        raise Mismatch(f"export {args}: a usage error printed on stdout")


def part_cli(terrastat, _dump, work, maps, _mutation):
    mapdir = os.path.dirname(os.path.dirname(maps[0]))
    terrain = maps[0]
    out = os.path.join(work, "out")
    os.makedirs(out)
    with open(terrain, "rb") as f:
        good = f.read()
    bad = {"random.tstat": os.urandom(4096), "empty.tstat": b"",
           "truncated.tstat": good[: len(good) // 2],
           "flipped.tstat": good[:-1] + bytes([good[-1] ^ 0x10]),  # the CRC's last byte
           "drive.tsq": open(os.path.join(mapdir, "drive.tsq"), "rb").read()}
    for name, data in bad.items():
        with open(os.path.join(work, name), "wb") as f:
            f.write(data)
    # Existing outputs, which every failing run must leave as they are.
    for ext in ("csv", "pcd", "ply", "tif"):
        with open(os.path.join(out, "old." + ext), "w") as f:
            f.write("existing " + ext + "\n")
    old = os.path.join(out, "old")
    for name, why in (("random.tstat", "not a terrastat map file"),
                      ("empty.tstat", "truncated"), ("truncated.tstat", "truncated"),
                      ("flipped.tstat", "checksum mismatch"), ("drive.tsq", "not a terrastat map file")):
        expect(terrastat, [os.path.join(work, name), "--out", old], 1, why, out)
    expect(terrastat, [work, "--out", old], 1, "is a directory", out)
    expect(terrastat, [os.path.join(work, "missing.tstat"), "--out", old], 1, "No such file",
           out)
    # Unwritable destinations: under a file, and one of the four a folder (all or nothing).
    expect(terrastat, [terrain, "--out", os.path.join(out, "old.csv", "x")], 1, "cannot write",
           out)
    # A write that fails part-way: a 64 KiB file-size limit, below every terrain export's size.
    expect(terrastat, [terrain, "--out", old], 1, "File too large", out,
           lambda: resource.setrlimit(resource.RLIMIT_FSIZE, (65536, 65536)))
    os.makedirs(os.path.join(out, "dir.ply"))
    expect(terrastat, [terrain, "--out", os.path.join(out, "dir")], 1, "is a directory", out)
    expect(terrastat, [terrain, "--out", old, "--format", "csv,gif"], 2, "--format", out)
    expect(terrastat, [terrain, "--out", old, "--format", "csv,csv"], 2, "given twice", out)
    expect(terrastat, [terrain, "--out", old, "--confidence", "1.5"], 2, "--confidence", out)
    expect(terrastat, [terrain], 2, "--out", out)
    expect(terrastat, [terrain, maps[1], "--out", old], 2, "exactly one MAP", out)
    # Success replaces the old files whole and leaves no temporary.
    p = run([terrastat, "export", terrain, "--out", old, "--format", "csv,ply", "--json"])
    summary = json.loads(p.stdout) if p.returncode == 0 else {}
    if summary.get("known_cells", 0) <= 0 or summary.get("kind") != "terrain":
        raise Mismatch(f"export over old files: exit {p.returncode}: {p.stdout} {p.stderr}")
    names = sorted(os.listdir(out))
    if any(".tmp." in n for n in names) or open(old + ".pcd").read() != "existing pcd\n" or \
            not open(old + ".csv").read().startswith("x_m,y_m,"):
        raise Mismatch(f"export over old files: folder {names}")
    print("export_check: bad inputs and outputs refused, old files kept")


def main():
    args = sys.argv[1:]
    mutation = None
    if "--mutate" in args:
        i = args.index("--mutate")
        mutation = args[i + 1]
        del args[i:i + 2]
    terrastat, dump, mapdir, work, part = args
    BINARIES.update((terrastat, dump))
    if part == "maps":
        make_maps(terrastat, mapdir)
        return 0
    maps = map_paths(mapdir)
    if not all(os.path.isfile(m) for m in maps):
        sys.exit(f"export_check: no maps in {mapdir} (the export_maps fixture did not run)")
    if os.path.isdir(work):
        shutil.rmtree(work)
    os.makedirs(work)
    fn = {"points": part_points, "geotiff": part_geotiff, "cli": part_cli}[part]
    try:
        fn(terrastat, dump, work, maps, mutation)
    except Mismatch as e:
        print(f"export_check: MISMATCH: {e}")
        return 0 if mutation else 1
    if mutation:
        print(f"export_check: the mutation '{mutation}' was not caught")
        return 1
    return 0


if __name__ == "__main__":
    sys.exit(main())
