#!/usr/bin/env python3
"""Round trips of `terrastat export` (docs/export.md) through independent readers.

usage: export_check.py TERRASTAT EXPORT_DUMP MAPDIR WORKDIR PART
                       [--mutate value|origin|geodetic]

PART `maps` makes a short simulated drive and its maps (`terrastat simulate` + `replay`) in
MAPDIR (the ctest fixture the other parts share): from a `.tsq` (poses already local: maps
without a geodetic origin) in MAPDIR/maps, and from the same kind of drive in wire formats
(`simulate --pcap --ins`, `replay --pcap --ins`: the NovAtel stream's geodetic poses, so the
maps carry the map frame's WGS-84 origin) in MAPDIR/geo. The other parts export the terrain and
the traversability map found there into WORKDIR and compare every exported file with the
same map loaded through the library (EXPORT_DUMP prints it from load_terrain_map /
load_trav_map):

  points   CSV (Python's csv module), PCD and PLY (headers and binary records parsed here
           with struct): the same set of known cells, every value equal — exactly in CSV
           (17 significant digits round-trip a double), exactly after rounding the reference
           to float32 in PCD/PLY (the writer's type; Python's float32 packing rounds to
           nearest, as the C++ cast does).
  geotiff  gdalinfo -json (size, geotransform = origin and cell size, band names, NaN nodata,
           a local engineering CRS for the maps without a geodetic origin) and
           gdal_translate to raw float32 (every pixel: the known cells' values, NaN for every
           unknown cell).
  geocrs   the geo-referenced maps: gdalinfo -json (the geotransform as above; a projected
           CRS, transverse Mercator on WGS 84 whose natural origin is the map file's geodetic
           origin as the library reads it) and gdaltransform (PROJ) from the GeoTIFF's CRS to
           WGS-84 longitude/latitude at the map origin and the raster's corners, against the
           map frame's own definition computed here: local ENU about the origin, through
           ECEF (closed form forward, iterated inverse).
  cli      bad inputs and outputs: exit 1 with the reason, the existing outputs unchanged,
           no temporary left; usage errors exit 2.

--mutate changes the reference (one value by 1 mm / 0.001, every cell shifted by one
column, i.e. a wrong origin, or the geodetic origin's latitude moved by 1e-6 degree, 0.11 m):
the comparison must then fail. In that mode the exit status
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


def map_paths(mapdir, sub="maps"):
    return [os.path.join(mapdir, sub, n) for n in ("terrain.tstat", "traversability.tstat")]


def make_maps(terrastat, mapdir):
    if os.path.isdir(mapdir):
        shutil.rmtree(mapdir)
    os.makedirs(mapdir)
    seq = os.path.join(mapdir, "drive.tsq")
    pcap, ins = os.path.join(mapdir, "drive.pcap"), os.path.join(mapdir, "drive-ins.bin")
    for args in ([terrastat, "simulate", "--length", "3", "--out", seq, "--quiet"],
                 [terrastat, "replay", seq, "--out", os.path.join(mapdir, "maps"), "--quiet"],
                 [terrastat, "simulate", "--length", "3", "--pcap", pcap, "--ins", ins,
                  "--quiet"],
                 [terrastat, "replay", "--pcap", pcap, "--ins", ins, "--out",
                  os.path.join(mapdir, "geo"), "--quiet"]):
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
        elif f[0] == "geodetic":
            grid["geo"] = (f[1] == "1", float(f[2]), float(f[3]), float(f[4]))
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
    elif mutation == "geodetic":
        set_, lat, lon, h = grid["geo"]
        grid["geo"] = (set_, lat + 1e-6, lon, h)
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
        if grid["geo"][0]:
            raise Mismatch(f"{path}: a map from a .tsq has a geodetic origin {grid['geo']}")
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


WGS84_A = 6378137.0
WGS84_F = 1.0 / 298.257223563
WGS84_E2 = WGS84_F * (2.0 - WGS84_F)


def ecef(lat_deg, lon_deg, h):
    la, lo = math.radians(lat_deg), math.radians(lon_deg)
    n = WGS84_A / math.sqrt(1.0 - WGS84_E2 * math.sin(la) ** 2)
    return ((n + h) * math.cos(la) * math.cos(lo), (n + h) * math.cos(la) * math.sin(lo),
            (n * (1.0 - WGS84_E2) + h) * math.sin(la))


def enu_to_geodetic(origin, e, n, u=0.0):
    """The map frame's point (e, n, u) as WGS-84 (lat, lon) in degrees: local ENU about
    `origin` (lat, lon, h), through ECEF; the inverse iterated to convergence (1e-15 rad)."""
    lat0, lon0, h0 = origin
    la, lo = math.radians(lat0), math.radians(lon0)
    x0, y0, z0 = ecef(lat0, lon0, h0)
    x = x0 - math.sin(lo) * e - math.sin(la) * math.cos(lo) * n + math.cos(la) * math.cos(lo) * u
    y = y0 + math.cos(lo) * e - math.sin(la) * math.sin(lo) * n + math.cos(la) * math.sin(lo) * u
    z = z0 + math.cos(la) * n + math.sin(la) * u
    p = math.hypot(x, y)
    lat = math.atan2(z, p * (1.0 - WGS84_E2))
    for _ in range(20):
        nn = WGS84_A / math.sqrt(1.0 - WGS84_E2 * math.sin(lat) ** 2)
        h = p / math.cos(lat) - nn
        lat = math.atan2(z, p * (1.0 - WGS84_E2 * nn / (nn + h)))
    return math.degrees(lat), math.degrees(math.atan2(y, x))


def wkt_parameter(wkt, name):
    key = f'PARAMETER["{name}",'
    i = wkt.find(key)
    if i < 0:
        raise Mismatch(f"the CRS has no {name}: {wkt[:200]}")
    return float(wkt[i + len(key):].split(",", 1)[0])


def part_geocrs(terrastat, dump, work, _maps, mutation):
    if not shutil.which("gdalinfo") or not shutil.which("gdaltransform"):
        print("export_check: gdalinfo/gdaltransform not installed (gdal-bin); skipped")
        sys.exit(77)
    for path in map_paths(os.path.dirname(os.path.dirname(_maps[0])), "geo"):
        grid, _cells = load_reference(dump, path, mutation)
        is_set, lat0, lon0, h0 = grid["geo"]
        if not is_set:
            raise Mismatch(f"{path}: a map replayed from a NovAtel stream has no geodetic origin")
        tif = os.path.join(work, grid["kind"])
        export(terrastat, path, tif, "tif")
        tif += ".tif"
        p = run(["gdalinfo", "-json", tif])
        if p.returncode != 0:
            raise Mismatch(f"gdalinfo {tif}: {p.stderr}")
        info = json.loads(p.stdout)
        res, nx, ny = grid["res"], grid["nx"], grid["ny"]
        gt = [grid["ox"] * res, res, 0.0, (grid["oy"] + ny) * res, 0.0, -res]
        if info["geoTransform"] != gt:
            raise Mismatch(f"{tif}: geotransform {info['geoTransform']}, expected {gt}")
        wkt = info["coordinateSystem"]["wkt"]
        if not wkt.startswith("PROJCRS") or 'METHOD["Transverse Mercator"' not in wkt or \
                'BASEGEOGCRS["WGS 84"' not in wkt:
            raise Mismatch(f"{tif}: not transverse Mercator on WGS 84: {wkt[:200]}")
        # The WKT prints the parameters in decimal (up to 15 significant digits): 1e-9 deg
        # (0.1 mm) is that printing; the geodetic mutation moves the latitude by 1e-6 deg.
        # The scale at the origin: metres at the origin's height h0 over the ellipsoid's
        # Gaussian mean radius sqrt(M N) there (geotiff_export.hpp).
        w = 1.0 - WGS84_E2 * math.sin(math.radians(lat0)) ** 2
        rg = math.sqrt(WGS84_A * (1.0 - WGS84_E2) / w ** 1.5 * WGS84_A / math.sqrt(w))
        for name, want in (("Latitude of natural origin", lat0),
                           ("Longitude of natural origin", lon0),
                           ("Scale factor at natural origin", (rg + h0) / rg),
                           ("False easting", 0.0), ("False northing", 0.0)):
            got = wkt_parameter(wkt, name)
            if abs(got - want) > 1e-9:
                raise Mismatch(f"{tif}: {name} {got!r}, the map file has {want!r}")
        # Map-frame points (the origin, the raster's corners) through PROJ from the
        # GeoTIFF's CRS to longitude/latitude, against ENU about the origin computed above.
        srs = os.path.join(work, grid["kind"] + ".wkt")
        with open(srs, "w") as f:
            f.write(wkt)
        x0, y1 = gt[0], gt[3]
        x1, y0 = x0 + nx * res, y1 - ny * res
        points = [(0.0, 0.0), (x0, y1), (x1, y1), (x0, y0), (x1, y0)]
        p = run(["gdaltransform", "-s_srs", srs, "-t_srs", "+proj=longlat +datum=WGS84 +no_defs",
                 "-output_xy"], input="".join(f"{x!r} {y!r}\n" for x, y in points))
        if p.returncode != 0:
            raise Mismatch(f"gdaltransform: {p.stderr}")
        got = [tuple(float(v) for v in line.split()) for line in p.stdout.splitlines()]
        if len(got) != len(points):
            raise Mismatch(f"gdaltransform gave {p.stdout!r}")
        worst = 0.0
        for (e, n), (lon, lat) in zip(points, got):
            rlat, rlon = enu_to_geodetic((lat0, lon0, h0), e, n)
            # Metres on the ground: a degree of latitude ~111 km, of longitude cos(lat) that.
            d = math.hypot((lat - rlat) * 111320.0,
                           (lon - rlon) * 111320.0 * math.cos(math.radians(rlat)))
            worst = max(worst, d)
        # Transverse Mercator about the origin, scaled to its height, and the ENU tangent
        # plane agree to O(d^3/R^2) and O(h0 d e'^2/R) (~1e-8 and ~4e-6 m at these 70 m and
        # 200 m), PROJ's series to well under a mm this close to its central meridian: 0.1 mm
        # still catches an origin 1e-6 deg (0.11 m) off, and a scale of 1 (2.2 mm here).
        if worst > 1e-4:
            raise Mismatch(f"{tif}: the CRS puts map-frame points {worst:.4f} m from where the "
                           f"map frame has them")
        print(f"export_check: {grid['kind']}: transverse Mercator about {lat0:.9f}, {lon0:.9f}; "
              f"geotransform exact; map-frame points within {worst * 1e3:.6f} mm of ENU")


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
    fn = {"points": part_points, "geotiff": part_geotiff, "geocrs": part_geocrs,
          "cli": part_cli}[part]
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
