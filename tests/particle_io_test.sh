#!/usr/bin/env bash
# The particle readers against files an independent writer makes (numpy):
# PLY binary little- and big-endian and ASCII with every optional property,
# legacy VTK binary and ASCII, and the real SPlisHSPlasH frames; then each
# bad input gets one located error line, exit 1 and no output; zero
# particles give an empty result; a mesh of particles is the same at 1 and
# 2 threads. Usage: particle_io_test.sh SOFTVDB DATA_DIR
set -u
softvdb=$(realpath "$1")
data=$(realpath "$2")
# Debian's interpreter, where python3-numpy installs (another python3 may come first on PATH).
py=/usr/bin/python3
[ -x "$py" ] || py=$(command -v python3)
"$py" -c 'import numpy' 2>/dev/null || { echo "SKIP: python3 with numpy is needed (apt-get install python3-numpy)"; exit 77; }
work=$(mktemp -d)
trap 'rm -rf "$work"' EXIT
cd "$work" || exit 1
passed=0
failed=0
pass() { passed=$((passed + 1)); }
fail() { failed=$((failed + 1)); echo "FAIL: $*"; }

"$py" - <<'PY'
import numpy as np
rng = np.random.default_rng(7)
n = 500
pos = rng.uniform(-1, 1, (n, 3))
vel = rng.uniform(-2, 2, (n, 3)).astype(np.float32)
col = rng.integers(0, 256, (n, 3)).astype(np.uint8)
rad = rng.uniform(0.02, 0.05, n).astype(np.float32)
ids = np.arange(n, dtype=np.int32) * 3
np.save("expected_pos.npy", pos)

def ply(name, fmt):
    head = ("ply\nformat %s 1.0\ncomment written by numpy\nelement vertex %d\nproperty double x\nproperty double y\n"
            "property double z\nproperty float radius\nproperty float vx\nproperty float vy\nproperty float vz\n"
            "property uchar red\nproperty uchar green\nproperty uchar blue\nproperty int id\nproperty float extra\n"
            "end_header\n") % (fmt, n)
    if fmt == "ascii":
        with open(name, "w") as f:
            f.write(head)
            for i in range(n):
                f.write("%r %r %r %r %r %r %r %d %d %d %d 0\n" % (*pos[i], float(rad[i]), *map(float, vel[i]), *col[i], ids[i]))
        return
    e = "<" if fmt == "binary_little_endian" else ">"
    dt = np.dtype([("x", e + "f8"), ("y", e + "f8"), ("z", e + "f8"), ("r", e + "f4"), ("vx", e + "f4"), ("vy", e + "f4"),
                   ("vz", e + "f4"), ("red", "u1"), ("green", "u1"), ("blue", "u1"), ("id", e + "i4"), ("extra", e + "f4")])
    a = np.zeros(n, dt)
    a["x"], a["y"], a["z"], a["r"] = pos[:, 0], pos[:, 1], pos[:, 2], rad
    a["vx"], a["vy"], a["vz"] = vel[:, 0], vel[:, 1], vel[:, 2]
    a["red"], a["green"], a["blue"], a["id"] = col[:, 0], col[:, 1], col[:, 2], ids
    with open(name, "wb") as f:
        f.write(head.encode())
        f.write(a.tobytes())

ply("le.ply", "binary_little_endian")
ply("be.ply", "binary_big_endian")
ply("ascii.ply", "ascii")

def vtk(name, binary):
    with open(name, "wb") as f:
        f.write(b"# vtk DataFile Version 4.1\nnumpy particles\n" + (b"BINARY\n" if binary else b"ASCII\n"))
        f.write(b"DATASET UNSTRUCTURED_GRID\nPOINTS %d float\n" % n)
        p32 = pos.astype(np.float32)
        f.write(p32.astype(">f4").tobytes() + b"\n" if binary else ("\n".join(" ".join(repr(float(v)) for v in r) for r in p32) + "\n").encode())
        cells = np.column_stack([np.ones(n, np.int32), np.arange(n, dtype=np.int32)])
        f.write(b"CELLS %d %d\n" % (n, 2 * n))
        f.write(cells.astype(">i4").tobytes() + b"\n" if binary else ("\n".join("1 %d" % i for i in range(n)) + "\n").encode())
        f.write(b"CELL_TYPES %d\n" % n)
        f.write(np.ones(n, ">i4").tobytes() + b"\n" if binary else ("1\n" * n).encode())
        f.write(b"POINT_DATA %d\nSCALARS id unsigned_int 1\nLOOKUP_TABLE id_table\n" % n)
        f.write(ids.astype(">u4").tobytes() + b"\n" if binary else ("\n".join(str(i) for i in ids) + "\n").encode())
        f.write(b"FIELD FieldData 1\nvelocity 3 %d float\n" % n)
        f.write(vel.astype(">f4").tobytes() + b"\n" if binary else ("\n".join(" ".join(repr(float(v)) for v in r) for r in vel) + "\n").encode())
    np.save("expected_pos32.npy", pos.astype(np.float32).astype(np.float64))

vtk("bin.vtk", True)
vtk("ascii.vtk", False)
PY

# bounds FILE OPTIONS: the bounds line info prints.
bounds() { "$softvdb" info "$@" 2>&1 | sed -n 's/^bounds *//p'; }
# The keys' boxes are the particles' positions ± their supports.
expected=$("$py" -c "
import numpy as np
p = np.load('expected_pos.npy'); r = np.random.default_rng(7); r.uniform(-1,1,(500,3)); r.uniform(-2,2,(500,3)); r.integers(0,256,(500,3))
rad = r.uniform(0.02, 0.05, 500).astype(np.float32).astype(np.float64); s = 4 * rad
lo = (p - s[:, None]).min(0); hi = (p + s[:, None]).max(0)
print('[%.4g, %.4g, %.4g] to [%.4g, %.4g, %.4g]' % (*lo, *hi))")
for f in le.ply be.ply ascii.ply; do
    got=$(bounds "$f")
    [ "$got" = "$expected" ] && pass || fail "$f: bounds $got, expected $expected"
    "$softvdb" info "$f" | grep -q '^keys        500 (500 sphere' && pass || fail "$f: not 500 keys"
done
expected32=$("$py" -c "
import numpy as np
p = np.load('expected_pos32.npy'); lo = p.min(0) - 0.1; hi = p.max(0) + 0.1
print('[%.4g, %.4g, %.4g] to [%.4g, %.4g, %.4g]' % (*lo, *hi))")
for f in bin.vtk ascii.vtk; do
    got=$(bounds "$f" --particle-radius 0.025)
    [ "$got" = "$expected32" ] && pass || fail "$f: bounds $got, expected $expected32"
done
# The same particles mesh to the same file from each encoding.
for f in le.ply be.ply ascii.ply; do "$softvdb" mesh "$f" -q -o "mesh_${f%.ply}.ply"; done
cmp -s mesh_le.ply mesh_be.ply && cmp -s mesh_le.ply mesh_ascii.ply && pass || fail "the PLY encodings mesh differently"
for f in bin.vtk ascii.vtk; do "$softvdb" mesh "$f" --particle-radius 0.025 -q -o "mesh_${f%.vtk}.obj"; done
cmp -s mesh_bin.obj mesh_ascii.obj && pass || fail "the VTK encodings mesh differently"
# Particles with colours mesh with them; particles without (the VTK files)
# mesh with none, unless a scene gives their source one.
grep -aq '^property uchar red$' mesh_le.ply && pass || fail "a PLY of coloured particles meshed without colours"
[ "$(grep -m1 '^v ' mesh_bin.obj | wc -w)" = 4 ] && pass || fail "particles without colours meshed with: $(grep -m1 '^v ' mesh_bin.obj)"
"$softvdb" mesh bin.vtk --particle-radius 0.025 -q -o mesh_bin.ply
grep -aq '^property uchar red$' mesh_bin.ply && fail "a PLY of particles without colours has colours" || pass
printf 'particles:\n  - {file: bin.vtk, radius: 0.025, color: [1, 0, 0]}\n' >tinted.yaml
"$softvdb" mesh tinted.yaml -q -o tinted.obj
[ "$(grep -m1 '^v ' tinted.obj | awk '{print $5, $6, $7}')" = "1.0000 0.0000 0.0000" ] && pass || fail "a source's color: $(grep -m1 '^v ' tinted.obj)"

# The real SPlisHSPlasH frames.
for f in "$data"/*.vtk; do
    out=$("$softvdb" info "$f" --particle-radius 0.025 2>&1)
    grep -q '^keys        4732 (4732 sphere' <<<"$out" && pass || fail "$(basename "$f"): $out"
done
"$softvdb" mesh "$data/double_dam_break_frame_01_4732_particles.vtk" --particle-radius 0.025 --threads 1 -q -o t1.ply
"$softvdb" mesh "$data/double_dam_break_frame_01_4732_particles.vtk" --particle-radius 0.025 --threads 2 -q -o t2.ply
cmp -s t1.ply t2.ply && pass || fail "a particle mesh differs at 1 and 2 threads"
# Every vector path the CPU runs writes the scalar path's bytes (grid and
# mesh, isotropic and anisotropic), and an unknown path is refused.
frame=$data/double_dam_break_frame_01_4732_particles.vtk
SOFTVDB_SIMD=scalar "$softvdb" vdb "$frame" --particle-radius 0.025 -q -o s.vdb
SOFTVDB_SIMD=scalar "$softvdb" mesh "$frame" --particle-radius 0.025 --anisotropic -q -o s.ply
SOFTVDB_SIMD=scalar "$softvdb" mesh "$frame" --particle-radius 0.025 -q -o si.ply
SOFTVDB_SIMD=scalar "$softvdb" vdb "$frame" --particle-radius 0.025 --anisotropic --grids surface -q -o sa.vdb
for path in sse2 avx avx512; do
    if ! SOFTVDB_SIMD=$path "$softvdb" info "$frame" --particle-radius 0.025 >/dev/null 2>&1; then
        echo "not on this CPU: $path"
        continue
    fi
    SOFTVDB_SIMD=$path "$softvdb" vdb "$frame" --particle-radius 0.025 -q -o "$path.vdb"
    SOFTVDB_SIMD=$path "$softvdb" mesh "$frame" --particle-radius 0.025 --anisotropic -q -o "$path.ply"
    SOFTVDB_SIMD=$path "$softvdb" mesh "$frame" --particle-radius 0.025 -q -o "${path}i.ply"
    SOFTVDB_SIMD=$path "$softvdb" vdb "$frame" --particle-radius 0.025 --anisotropic --grids surface -q -o "${path}a.vdb"
    cmp -s s.vdb "$path.vdb" && pass || fail "the $path grid differs from the scalar one"
    cmp -s sa.vdb "${path}a.vdb" && pass || fail "the $path anisotropic level set differs from the scalar one"
    cmp -s s.ply "$path.ply" && pass || fail "the $path anisotropic mesh differs from the scalar one"
    cmp -s si.ply "${path}i.ply" && pass || fail "the $path mesh (its normals) differs from the scalar one"
done
rm -f ./*.vdb s.ply si.ply sse2.ply avx.ply avx512.ply sse2i.ply avxi.ply avx512i.ply
"$softvdb" mesh "$data/double_dam_break_frame_01_4732_particles.vtk" --particle-radius 0.025 -o dam.obj 2>/dev/null | grep -q ', closed$' && pass || fail "the dam break mesh is not closed"

# A scene file with a particle source beside a key; a sequence of frames.
printf 'magic: 0.6\nvoxel_size: 0.0125\nparticles:\n  - {file: le.ply, support_radius: 4}\nkeys:\n  - {shape: sphere, center: [0, 0, 0], radius: 0.1}\n' >mixed.yaml
"$softvdb" info mixed.yaml | grep -q '^keys        501 (501 sphere' && pass || fail "a scene's particle source and key"
mkdir seq
cp "$data/double_dam_break_frame_01_4732_particles.vtk" seq/fluid_0001.vtk
cp "$data/double_dam_break_frame_26_4732_particles.vtk" seq/fluid_0003.vtk
out=$("$softvdb" info 'seq/fluid_####.vtk' --particle-radius 0.025 --frames 1 2>&1)
grep -q '^frames      2 (from 1 to 3' <<<"$out" && pass || fail "a sequence's frames are its files: $out"
# A gap: every file is a frame; a range across the gap names the missing file.
"$softvdb" mesh 'seq/fluid_####.vtk' --particle-radius 0.025 -q -o 'seq/g_####.ply' && [ -s seq/g_0001.ply ] \
    && [ -s seq/g_0003.ply ] && [ ! -e seq/g_0002.ply ] && pass || fail "a sequence with a gap"
rm -f seq/g_*.ply
err=$("$softvdb" mesh 'seq/fluid_####.vtk' --particle-radius 0.025 --frames 1-3 -q -o 'seq/g_####.ply' 2>&1)
[ $? -eq 1 ] && grep -q 'frame 2: the particle file seq/fluid_0002.vtk does not exist' <<<"$err" && [ ! -e seq/g_0001.ply ] \
    && pass || fail "a range across a gap: $err"
# A sequence written over its own files is refused before anything is made.
cp le.ply seq/over_0001.ply
err=$("$softvdb" mesh 'seq/over_####.ply' -q -o 'seq/over_####.ply' 2>&1)
[ $? -eq 1 ] && grep -q 'the output seq/over_0001.ply is an input of this run (the particle file of frame 1)' <<<"$err" \
    && cmp -s seq/over_0001.ply le.ply && pass || fail "a sequence's output over its inputs: $err"
rm -f seq/over_0001.ply
"$softvdb" mesh 'seq/fluid_####.vtk' --particle-radius 0.025 --frame 3 -q -o 'seq/m_####.ply' && [ -s seq/m_0003.ply ] && pass || fail "a frame of a sequence"
cmp -s seq/m_0003.ply <("$softvdb" mesh "$data/double_dam_break_frame_26_4732_particles.vtk" --particle-radius 0.025 -q -o seq/alone.ply && cat seq/alone.ply) && pass || fail "a sequence frame differs from its file alone"

# Anisotropic kernels: the dam break's particles become ellipsoids (the
# lone splashes stay spheres), a closed mesh, the same at 1 and 2 threads;
# a scene's parameters are read and checked.
dam="$data/double_dam_break_frame_01_4732_particles.vtk"
out=$("$softvdb" info "$dam" --particle-radius 0.025 --anisotropic 2>&1)
grep -Eq '^keys        4732 \(.*superellipsoid' <<<"$out" && pass || fail "anisotropic keys: $out"
"$softvdb" mesh "$dam" --particle-radius 0.025 --anisotropic --threads 1 -q -o a1.ply
"$softvdb" mesh "$dam" --particle-radius 0.025 --anisotropic --threads 2 -q -o a2.ply
cmp -s a1.ply a2.ply && pass || fail "an anisotropic mesh differs at 1 and 2 threads"
cmp -s a1.ply t1.ply && fail "--anisotropic changed nothing" || pass
"$softvdb" mesh "$dam" --particle-radius 0.025 --anisotropic -o a.obj 2>/dev/null | grep -q ', closed$' && pass || fail "the anisotropic mesh is not closed"
printf 'particles:\n  - {file: %s, radius: 0.025, anisotropy: {max_ratio: 3, min_neighbours: 10, smoothing: 0.5, neighbour_radius: 1.5}}\n' "$dam" >aniso.yaml
"$softvdb" info aniso.yaml | grep -Eq '^keys        4732 \(.*superellipsoid' && pass || fail "a scene's anisotropy mapping"
"$softvdb" mesh aniso.yaml --voxel-size 0.0125 --magic 0.6 --threads 1 -q -o amap.ply
cmp -s amap.ply a1.ply && fail "a scene's anisotropy parameters changed nothing" || pass

# refused NAME PATTERN ARGS...: exit 1, one error line with PATTERN, no output.
refused() {
    local name=$1 pattern=$2; shift 2
    local err code
    err=$(timeout 60 "$softvdb" "$@" 2>&1 >/dev/null)
    code=$?
    if [ "$code" -ne 1 ] || [ "$(printf '%s\n' "$err" | grep -c .)" -ne 1 ] || ! grep -q "^softvdb: error: .*$pattern" <<<"$err"; then
        fail "$name: exit $code: $err"
    elif ls | grep -q '^out\.'; then
        fail "$name: an output was written"
    else
        pass
    fi
}
head -c 3000 le.ply >truncated.ply
refused truncated_ply "truncated.ply:4: element vertex 500 needs more bytes than the file holds" mesh truncated.ply -o out.obj
sed 's/element vertex 500/element vertex 99999999999/' le.ply >huge.ply
refused count_past_the_file "huge.ply:4: element vertex 99999999999 needs" mesh huge.ply -o out.obj
printf 'ply\nformat binary_little_endian 1.0\nelement vertex 1\nproperty float x\nproperty float y\nproperty float z\nproperty float radius\nend_header\n' >nan.ply
"$py" -c "import numpy as np; open('nan.ply','ab').write(np.array([0, np.nan, 0, 0.1], '<f4').tobytes())"
refused nan_position "nan.ply: particle 0: position is not finite" mesh nan.ply -o out.obj
printf 'ply\nformat binary_little_endian 1.0\nelement vertex 1\nproperty float x\nproperty float y\nproperty float z\nproperty float radius\nend_header\n' >neg.ply
"$py" -c "import numpy as np; open('neg.ply','ab').write(np.array([0, 0, 0, -0.1], '<f4').tobytes())"
refused negative_radius "neg.ply: particle 0: radius must be finite and > 0" mesh neg.ply -o out.obj
printf 'ply\nformat ascii 1.0\nelement vertex 1\nproperty quad x\nend_header\n1\n' >type.ply
refused unknown_type "type.ply:4:1: unknown type 'quad'" info type.ply
printf 'ply\nformat ascii 1.0\nelement vertex 1\nproperty float y\nproperty float z\nend_header\n1 2\n' >nox.ply
refused missing_x "nox.ply:3: element vertex has no property x" info nox.ply
: >empty.ply
refused empty_file "empty.ply: is empty" info empty.ply
refused no_radius "gives no radius per particle: give one with --particle-radius" info bin.vtk
head -c 5000 bin.vtk >cut.vtk
refused truncated_vtk "cut.vtk:.*truncated" info cut.vtk --particle-radius 0.025
printf 'ply\nformat ascii 1.0\nelement vertex 0\nproperty float x\nproperty float y\nproperty float z\nend_header\n' >zero.ply
out=$("$softvdb" mesh zero.ply --particle-radius 0.1 -o zero.obj 2>&1)
[ $? -eq 0 ] && grep -q "0 vertices, 0 faces" <<<"$out" && pass || fail "zero particles: $out"
# No particles need no radius (a sequence before its emitter starts).
printf 'ply\nformat ascii 1.0\nelement vertex 0\nproperty float x\nproperty float y\nproperty float z\nproperty float radius\nend_header\n' >zero_r.ply
out=$("$softvdb" mesh zero_r.ply -o zero_r.obj 2>&1)
[ $? -eq 0 ] && grep -q "0 vertices, 0 faces" <<<"$out" && pass || fail "zero particles with a radius property: $out"
out=$("$softvdb" mesh zero.ply -o zero.obj 2>&1)
[ $? -eq 0 ] && grep -q "0 vertices, 0 faces" <<<"$out" && pass || fail "zero particles without any radius: $out"
# Counts whose products wrap 64 bits are refused, not read from the wrong bytes.
printf 'ply\nformat binary_little_endian 1.0\nelement extra 1152921504606846976\nproperty double a\nproperty double b\nelement vertex 1\nproperty float x\nproperty float y\nproperty float z\nend_header\n' >wrap.ply
"$py" -c "import numpy as np; open('wrap.ply','ab').write(np.array([5, 7], '<f8').tobytes() + np.zeros(3, '<f4').tobytes())"
refused wrapping_ply_count "wrap.ply:3: element extra 1152921504606846976 needs more bytes than the file holds" info wrap.ply --particle-radius 0.1
printf '# vtk DataFile Version 4.2\nx\nASCII\nDATASET POLYDATA\nPOINTS 6148914691236517206 float\n0 0 0 1 1 1\n' >wrap.vtk
refused wrapping_vtk_count "wrap.vtk:5: the count 6148914691236517206 is more than the file can hold" info wrap.vtk --particle-radius 0.1
printf '# vtk DataFile Version 4.2\nx\nASCII\nDATASET POLYDATA\nPOINTS 2 float\n0 0 0 1 1 1\nPOINT_DATA 3\n' >pointdata.vtk
refused point_data_count "pointdata.vtk:7: POINT_DATA 3 does not match the 2 POINTS" info pointdata.vtk --particle-radius 0.1
# A colour needs its three channels, as a velocity does.
printf 'ply\nformat ascii 1.0\nelement vertex 1\nproperty float x\nproperty float y\nproperty float z\nproperty uchar red\nproperty uchar green\nend_header\n0 0 0 1 2\n' >redgreen.ply
refused partial_colour "redgreen.ply:3:.*colours need all of red green blue" info redgreen.ply --particle-radius 0.1
# A colour must be a number of its type: NaN, or a uchar of 300.
printf 'ply\nformat binary_little_endian 1.0\nelement vertex 1\nproperty float x\nproperty float y\nproperty float z\nproperty float red\nproperty float green\nproperty float blue\nend_header\n' >nancolour.ply
"$py" -c "import numpy as np; open('nancolour.ply','ab').write(np.array([0, 0, 0, np.nan, 0, 0], '<f4').tobytes())"
refused nan_colour "nancolour.ply: particle 0: colour is not finite" mesh nancolour.ply --particle-radius 0.1 -o out.obj
printf 'ply\nformat ascii 1.0\nelement vertex 1\nproperty float x\nproperty float y\nproperty float z\nproperty uchar red\nproperty uchar green\nproperty uchar blue\nend_header\n0 0 0 300 0 0\n' >uchar.ply
refused uchar_range "uchar.ply:11:.*red: particle 0: 300 is not a value of its type" info uchar.ply --particle-radius 0.1

printf 'particles:\n  - {file: le.ply, anisotropy: {max_ratio: 0.5}}\n' >badratio.yaml
refused anisotropy_ratio "badratio.yaml:2:.*particles\\[0\\].anisotropy.max_ratio" info badratio.yaml
printf 'particles:\n  - {file: le.ply, anisotropy: {ratio: 3}}\n' >badfield.yaml
refused anisotropy_field "badfield.yaml:2:.*particles\\[0\\].anisotropy.ratio" info badfield.yaml
printf 'particles:\n  - {file: le.ply, anisotropy: maybe}\n' >badbool.yaml
refused anisotropy_bool "badbool.yaml:2:.*particles\\[0\\].anisotropy" info badbool.yaml
SOFTVDB_SIMD=avx3 refused simd_path "SOFTVDB_SIMD: unknown vector path 'avx3'" info le.ply
refused sequence_hole "frame 2: the particle file seq/fluid_0002.vtk does not exist" mesh 'seq/fluid_####.vtk' --particle-radius 0.025 --frames 1-3 -o 'out_####.ply'

# Point data of the arrays read must fit the points: a velocity of 124
# tuples for 125 points, or of 2 components, is named, not dropped.
"$py" - <<'PY'
import numpy as np
n = 125
pts = "\n".join("%d %d %d" % (i % 5, i // 5 % 5, i // 25) for i in range(n))
def write(name, array, extra=""):
    open(name, "w").write("# vtk DataFile Version 3.0\nx\nASCII\nDATASET POLYDATA\nPOINTS %d float\n%s\n%sPOINT_DATA %d\n%s"
                          % (n, pts, extra, n, array))
write("vel124.vtk", "FIELD FieldData 1\nvelocity 3 124 float\n" + "0 0 0\n" * 124)
write("vel2.vtk", "FIELD FieldData 1\nvelocity 2 125 float\n" + "0 0\n" * 125)
# What VTK and ParaView write beside the arrays read, all skipped.
write("extras.vtk", "FIELD FieldData 2\nvtkOriginalPointIds 1 125 vtkIdType\n" + "0\n" * 125
      + "NULL_ARRAY\nTENSORS t float\n" + "0 0 0 0 0 0 0 0 0\n" * 125
      + "COLOR_SCALARS c 3\n" + "0.5 0.5 0.5\n" * 125 + "SCALARS s float 1\nLOOKUP_TABLE lut\n" + "1\n" * 125
      + "LOOKUP_TABLE lut 2\n0 0 0 1\n1 1 1 1\nVECTORS v float\n" + "1 2 3\n" * 125)
# String and bit arrays, read past: ASCII, then binary with strings of a
# one- and a two-byte length (vtkDataWriter's prefixes) before the velocity.
write("strings.vtk", "FIELD FieldData 3\nnames 1 125 string\n" + "p%20a\n" * 125 + "flags 1 125 bit\n" + "1\n" * 125
      + "velocity 3 125 float\n" + "1 2 3\n" * 125)
def vtk_string(b):
    return (bytes([0xC0 | len(b)]) if len(b) < 64 else bytes([0x80 | len(b) >> 8, len(b) & 0xFF])) + b
p = np.array([[i % 5, i // 5 % 5, i // 25] for i in range(125)], ">f4")
strings = b"".join(vtk_string(b"x" * (i % 3) if i % 2 else b"y" * 70) for i in range(125))
bits = np.packbits(np.arange(125) % 2).tobytes()
open("strings_binary.vtk", "wb").write(b"# vtk DataFile Version 3.0\nx\nBINARY\nDATASET POLYDATA\nPOINTS 125 float\n"
    + p.tobytes() + b"\nPOINT_DATA 125\nFIELD FieldData 3\nnames 1 125 string\n" + strings + b"\nflags 1 125 bit\n" + bits
    + b"\nvelocity 3 125 float\n" + np.tile(np.array([1, 2, 3], ">f4"), 125).tobytes() + b"\n")
open("strings_cut.vtk", "wb").write(b"# vtk DataFile Version 3.0\nx\nBINARY\nDATASET POLYDATA\nPOINTS 125 float\n"
    + p.tobytes() + b"\nPOINT_DATA 125\nFIELD FieldData 1\nnames 1 125 string\n" + strings[:500])
# Binary ids as ParaView writes them (vtkIdType as 4-byte ints), and a
# signed_char array, before the velocity.
open("idtype_binary.vtk", "wb").write(b"# vtk DataFile Version 3.0\nx\nBINARY\nDATASET POLYDATA\nPOINTS 125 float\n"
    + p.tobytes() + b"\nPOINT_DATA 125\nFIELD FieldData 3\nvtkOriginalPointIds 1 125 vtkIdType\n"
    + np.arange(125, dtype=">i4").tobytes() + b"\nsmall 1 125 signed_char\n" + bytes(125)
    + b"\nvelocity 3 125 float\n" + np.tile(np.array([1, 2, 3], ">f4"), 125).tobytes() + b"\n")
# Binary points with a count that does not match their data.
p = np.array([[i % 5, i // 5 % 5, i // 25] for i in range(125)], ">f4")
open("count.vtk", "wb").write(b"# vtk DataFile Version 3.0\nx\nBINARY\nDATASET POLYDATA\nPOINTS 118 float\n"
                               + p.tobytes() + b"\n")
# A list property inside the vertex element, ASCII and binary, skipped.
head = "ply\nformat %s 1.0\nelement vertex 3\nproperty float x\nproperty float y\nproperty list uchar int idx\nproperty float z\nend_header\n"
open("list_ascii.ply", "w").write(head % "ascii" + "0 0 2 7 8 0\n1 0 0 0\n2 0 3 1 2 3 0\n")
rows = b"".join(np.array([x, 0], "<f4").tobytes() + bytes([k]) + np.arange(k, dtype="<i4").tobytes() + np.array([0], "<f4").tobytes()
                for x, k in [(0, 2), (1, 0), (2, 3)])
open("list_binary.ply", "wb").write((head % "binary_little_endian").encode() + rows)
open("list_x.ply", "w").write("ply\nformat ascii 1.0\nelement vertex 1\nproperty list uchar float x\nproperty float y\nproperty float z\nend_header\n1 0 0 0\n")
PY
refused velocity_tuples "vel124.vtk:.*velocity: 3 components × 124 tuples, where 125 points need 3 × 125" info vel124.vtk --particle-radius 0.1
refused velocity_components "vel2.vtk:.*velocity: 2 components × 125 tuples" info vel2.vtk --particle-radius 0.1
out=$("$softvdb" info extras.vtk --particle-radius 0.1 2>&1)
grep -q '^keys        125 (125 sphere' <<<"$out" && pass || fail "VTK extras (vtkIdType, NULL_ARRAY, TENSORS, COLOR_SCALARS, LOOKUP_TABLE): $out"
"$softvdb" vdb extras.vtk --particle-radius 0.1 --grids v -q -o extras_v.vdb && pass || fail "VECTORS v after the extras"
for f in strings.vtk strings_binary.vtk idtype_binary.vtk; do
    "$softvdb" vdb "$f" --particle-radius 0.1 --grids v -q -o strings_v.vdb && pass || fail "$f: string and bit arrays before a velocity"
done
refused string_cut "strings_cut.vtk:8: a string of 70 bytes runs past the end of the file: it is truncated" info strings_cut.vtk --particle-radius 0.1
refused binary_count_mismatch "count.vtk:.*unknown section '.*\\\\x.*' (a count before it may not match its binary data)" info count.vtk --particle-radius 0.1
for f in list_ascii.ply list_binary.ply; do
    got=$(bounds "$f" --particle-radius 0.1)
    [ "$got" = "[-0.4, -0.4, -0.4] to [2.4, 0.4, 0.4]" ] && pass || fail "$f: a list property in vertex: bounds $got"
done
refused list_x "list_x.ply:3: property x of element vertex is a list" info list_x.ply --particle-radius 0.1
# --particle-radius is every particle's, the file's radii too.
got=$(bounds le.ply --particle-radius 0.1)
want=$("$py" -c "
import numpy as np
p = np.load('expected_pos.npy'); lo = p.min(0) - 0.4; hi = p.max(0) + 0.4
print('[%.4g, %.4g, %.4g] to [%.4g, %.4g, %.4g]' % (*lo, *hi))")
[ "$got" = "$want" ] && pass || fail "--particle-radius over a file's radii: bounds $got, expected $want"
"$softvdb" info le.ply --particle-radius 0.1 | grep -q '^voxel size  0.05$' && pass || fail "--particle-radius sets the voxel size"
# A voxel size OpenVDB cannot hold, from the option, a scene or a radius.
refused tiny_voxel "--voxel-size must be between 2e-05 and 1e+09, got 1e-07" mesh le.ply --voxel-size 1e-7 -o out.obj
refused huge_voxel "--voxel-size must be between 2e-05 and 1e+09, got 1e+100" mesh le.ply --voxel-size 1e100 -o out.obj
printf 'voxel_size: 1e-7\nkeys:\n  - {shape: sphere, center: [0, 0, 0], radius: 1e-6}\n' >tiny.yaml
refused tiny_voxel_scene "tiny.yaml:1:.*voxel_size" mesh tiny.yaml -o out.obj
refused tiny_voxel_radius "the voxel size 5e-06 is outside 2e-05 to 1e+09" mesh le.ply --particle-radius 1e-5 -o out.obj
refused tiny_magic "--magic must be between 1e-30 and 1e+30, got 1e-50" mesh le.ply --magic 1e-50 -o out.obj
# A scene's particle source that is missing is named at its line; info
# prints nothing before the error.
printf 'voxel_size: 0.05\nparticles:\n  - {file: nope.ply, radius: 0.025}\n' >nope.yaml
refused missing_source "nope.yaml:3:.*particles\\[0\\].file: frame 0: the particle file nope.ply does not exist" mesh nope.yaml -o out.obj
out=$("$softvdb" info list_x.ply 2>/dev/null)
[ -z "$out" ] && pass || fail "info printed a report before its error: $out"

# ASCII rows hold exactly their properties; a header names each once; a
# float holds what a float can; "ply" may have trailing spaces.
printf 'ply \nformat ascii 1.0\nelement vertex 2\nproperty float x\nproperty float y\nproperty float z\nend_header\n0 0 0 5\n1 1 1\n' >extra.ply
refused extra_values "extra.ply:8: particle 0: more values than the 3 properties of element vertex" info extra.ply --particle-radius 0.1
printf 'ply\nformat ascii 1.0\nelement vertex 1\nproperty float x\nproperty float x\nproperty float z\nend_header\n0 0 0\n' >dup.ply
refused duplicate_property "dup.ply:5:1: element vertex has a second property x" info dup.ply --particle-radius 0.1
printf 'ply\nformat ascii 1.0\nelement vertex 1\nproperty float x\nproperty float y\nproperty float z\nend_header\n0 0 1e39\n' >f39.ply
refused float_overflow "f39.ply:8:.*z: particle 0: 1e+39 is not a value of its type" info f39.ply --particle-radius 0.1
printf 'ply\nformat ascii 1.0\nelement vertex 2\nproperty float x\nproperty float y\nproperty float z\nend_header\n0 0 1\n1 1 nan\n' >nanline.ply
refused ascii_nan_line "nanline.ply:9: particle 1: position is not finite" info nanline.ply --particle-radius 0.1

# A file cut inside an element after vertex (a mesh's faces) is a broken
# file, refused at that element's header line; whole, its vertices read.
printf 'ply\nformat ascii 1.0\nelement vertex 3\nproperty float x\nproperty float y\nproperty float z\nelement face 2\nproperty list uchar int vertex_indices\nend_header\n0 0 0\n1 0 0\n0 1 0\n3 0 1 2\n3 0 2 1\n' >faces_ascii.ply
head -n -1 faces_ascii.ply >faces_ascii_cut.ply
"$py" - <<'PY'
import numpy as np
head = b"ply\nformat binary_big_endian 1.0\nelement vertex 3\nproperty float x\nproperty float y\nproperty float z\nelement face 2\nproperty list uchar int vertex_indices\nend_header\n"
face = bytes([3]) + np.array([0, 1, 2], ">i4").tobytes()
body = np.array([[0, 0, 0], [1, 0, 0], [0, 1, 0]], ">f4").tobytes() + face + face
open("faces_binary.ply", "wb").write(head + body)
open("faces_binary_cut.ply", "wb").write(head + body[:-3])
PY
for f in faces_ascii.ply faces_binary.ply; do
    got=$(bounds "$f" --particle-radius 0.1)
    [ "$got" = "[-0.4, -0.4, -0.4] to [1.4, 1.4, 0.4]" ] && pass || fail "$f: vertices before faces: bounds $got"
done
refused cut_in_faces_ascii "faces_ascii_cut.ply:7: the file is truncated: it ends inside element face (2 rows), after the vertices" info faces_ascii_cut.ply --particle-radius 0.1
refused cut_in_faces_binary "faces_binary_cut.ply:7: the file is truncated: it ends inside element face" mesh faces_binary_cut.ply --particle-radius 0.1 -o out.obj

echo "$passed passed, $failed failed"
[ "$failed" -eq 0 ]
