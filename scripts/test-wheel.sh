#!/usr/bin/env bash
# The wheel's clean-room test: in a minimal Debian 12 root made with debootstrap (the base system and
# python3, python3-venv: none of the build's packages), a venv gets dist/'s wheel, then `bestpick demo` and
# `python -c "import bestpick; ..."` run on the data the wheel ships. Their results must be those of the developer
# build in .venv, compared field by field (the ranked picks, the grasp set, the nominal grasps; not the timings or
# the file paths), and every library the extension loads from the root must be on the manylinux policy's list.
#
# The root is made once and cached in ${BESTPICK_CACHE_DIR:-~/.cache/bestpick}/debian12-root; every run gets a
# fresh copy-on-write view of it (overlayfs, or a plain copy where overlayfs cannot be mounted), in a private mount
# namespace, so nothing of a run stays in the cache. The root has no network: the wheel's dependencies (numpy) are
# fetched on this machine by `pip download` for the wheel's platform and installed from that folder. Needs root.
set -euo pipefail
cd "$(dirname "$0")/.."

die() {
  echo "test-wheel: error: $*" >&2
  exit 1
}

[ "$(id -u)" -eq 0 ] || die "needs root (debootstrap, chroot and mounts); run it as root or with sudo"
shopt -s nullglob
wheels=(dist/bestpick-*-manylinux_*_x86_64.whl)
[ ${#wheels[@]} -eq 1 ] || die "expected one dist/bestpick-*-manylinux_*_x86_64.whl, found ${#wheels[@]}: run scripts/build-wheel.sh"
wheel=${wheels[0]}
tools=build/wheel/tools
[ -x "$tools/bin/auditwheel" ] || die "no $tools (auditwheel's venv): run scripts/build-wheel.sh"
# The developer build, which the wheel's results must equal.
if [ ! -x .venv/bin/bestpick ]; then
  echo "test-wheel: no developer build in .venv; making it (scripts/setup.sh)"
  bash scripts/setup.sh
fi
# The clean root, made once and cached (scripts/clean-root.sh).
bash scripts/clean-root.sh
root=${BESTPICK_CACHE_DIR:-$HOME/.cache/bestpick}/debian12-root
start=$SECONDS

tmp=$(mktemp -d "${TMPDIR:-/tmp}/bestpick-test-wheel.XXXXXX")
cleanup() {
  # The mounts live in the namespace of the run, which is gone by now; never remove through a mount all the same.
  if grep -q "^$tmp" <<< "$(findmnt -rn -o TARGET)"; then
    echo "test-wheel: error: mounts left under $tmp; not removing it" >&2
    return
  fi
  rm -rf --one-file-system "$tmp"
}
trap cleanup EXIT
share=$tmp/share
mkdir -p "$share/wheels" "$share/out" "$tmp/dev"

# The wheel and its dependencies, for the root's interpreter (Debian 12: CPython 3.11).
pyver=$(readlink "$root/usr/bin/python3")  # python3.11, read without running anything in the cached root
pyver=${pyver#python}
[[ "$pyver" =~ ^3\.[0-9]+$ ]] || die "cannot tell the clean root's Python version (usr/bin/python3 -> '$pyver')"
plat=$(basename "$wheel" .whl | awk -F- '{print $NF}')  # manylinux_2_36_x86_64
# pip takes the platform tags literally: the wheel's and every older glibc's (numpy's wheels are manylinux_2_28).
platforms=()
for ((minor = $(cut -d_ -f3 <<< "$plat"); minor >= 17; minor--)); do
  platforms+=(--platform "manylinux_2_${minor}_x86_64")
done
"$tools/bin/python" -m pip download -q --only-binary=:all: --python-version "$pyver" --implementation cp \
  "${platforms[@]}" -d "$share/wheels" "$wheel" || die "pip download of the wheel's dependencies failed"
cp "$wheel" "$share/wheels/"

# The system libraries the manylinux policy lets a wheel load from outside it (auditwheel's own list).
"$tools/bin/python" - "${plat%_x86_64}" > "$share/system-libs.txt" <<'EOF'
import json, sys
from importlib.resources import files
policies = json.loads(files("auditwheel.policy").joinpath("manylinux-policy.json").read_text())
print("\n".join(next(p for p in policies if p["name"] == sys.argv[1])["lib_whitelist"]))
EOF

# `python -c` on the shipped data: the API's grasp set and cycle, PNG (libpng) and mesh round trips, and a COLLADA
# file, which only assimp reads.
cat > "$share/api.py" <<'EOF'
import json, os, tempfile
import numpy as np
import bestpick
part = bestpick.Mesh.load(str(bestpick.data_path("conrod/conrod.ply")))
wireframe = bestpick.Wireframe.load(str(bestpick.data_path("conrod/wireframe.json")))
gripper = bestpick.Gripper.load(str(bestpick.data_path("grippers/default.json")))
grasps = bestpick.generate_grasps(part=part, wireframe=wireframe, gripper=gripper)
cycle = bestpick.run_cycle(str(bestpick.data_path("demo_pile/scene.json")), grasps, gripper)
picks = cycle.picks
out = tempfile.mkdtemp()
left = bestpick.read_gray_image(str(bestpick.data_path("demo_pile/left.png")))
bestpick.write_png(image=left, path=os.path.join(out, "left.png"))
meshes = {}
for ext in ("stl", "obj", "ply"):
    part.save(os.path.join(out, "part." + ext))
    back = bestpick.Mesh.load(os.path.join(out, "part." + ext))
    meshes[ext] = [back.num_vertices, back.num_faces, back.volume]
# A format only assimp reads (COLLADA): a tetrahedron of 10 cm legs, volume 1/6000 m^3.
with open(os.path.join(out, "tetra.dae"), "w") as dae:
    dae.write("""<?xml version="1.0" encoding="utf-8"?>
<COLLADA xmlns="http://www.collada.org/2005/11/COLLADASchema" version="1.4.1">
  <asset><unit name="meter" meter="1"/><up_axis>Z_UP</up_axis></asset>
  <library_geometries><geometry id="t"><mesh>
    <source id="t-p"><float_array id="t-a" count="12">0 0 0 0.1 0 0 0 0.1 0 0 0 0.1</float_array>
      <technique_common><accessor source="#t-a" count="4" stride="3">
        <param name="X" type="float"/><param name="Y" type="float"/><param name="Z" type="float"/>
      </accessor></technique_common></source>
    <vertices id="t-v"><input semantic="POSITION" source="#t-p"/></vertices>
    <triangles count="4"><input semantic="VERTEX" source="#t-v" offset="0"/><p>0 2 1 0 1 3 0 3 2 1 2 3</p></triangles>
  </mesh></geometry></library_geometries>
  <library_visual_scenes><visual_scene id="s"><node id="n"><instance_geometry url="#t"/></node></visual_scene>
  </library_visual_scenes>
  <scene><instance_visual_scene url="#s"/></scene>
</COLLADA>
""")
tetra = bestpick.Mesh.load(os.path.join(out, "tetra.dae"))
meshes["dae"] = [tetra.num_vertices, tetra.num_faces, round(tetra.volume * 6000, 6)]
print(json.dumps({
    "version": bestpick.__version__,
    "grasps": len(grasps), "grasp_Q": [float(q) for q in grasps.Q],
    "picks": [[int(c), int(g), float(q), int(level)] for c, g, q, level in
              zip(picks["candidate"], picks["grasp"], picks["Q"], picks["clearance_level"])],
    "png_round_trip": bool(np.array_equal(bestpick.read_gray_image(os.path.join(out, "left.png")), left)),
    "png_shape": list(left.shape), "meshes": meshes,
}))
EOF

# What runs inside the root: a venv, the wheel from the local folder, the demo and the API run.
cat > "$share/inside.sh" <<'EOF'
set -eu
share=/mnt/share
venv=/opt/bestpick
python3 -m venv "$venv"
"$venv/bin/python" -m pip install -q --no-index --find-links "$share/wheels" "$share/wheels/$1"
"$venv/bin/python" -m pip list --format=freeze > "$share/out/pip-list.txt"
for module in matplotlib mujoco coacd ray; do
  if "$venv/bin/python" -c "import $module" 2> /dev/null; then
    echo "the clean root's venv has $module: the test needs the bare wheel" >&2
    exit 1
  fi
done
mkdir -p /root/run
cd /root/run
"$venv/bin/bestpick" demo -o "$share/out/demo" > "$share/out/demo.txt"
"$venv/bin/python" -c "$(cat "$share/api.py")" > "$share/out/api.json"
# Every shared library the extension loads, as the root's dynamic loader finds them.
/lib64/ld-linux-x86-64.so.2 --list "$venv"/lib/python3*/site-packages/bestpick/_core.*.so > "$share/out/core-libs.txt"
EOF

# A private mount namespace: the root's view, /proc, /dev, /sys and the shared folder exist only inside it and go
# with it, whatever happens.
cat > "$tmp/namespace.sh" <<'EOF'
set -eu
root=$1 tmp=$2 wheel=$3
mkdir -p "$tmp/upper" "$tmp/work" "$tmp/merged"
if ! mount -t overlay overlay -o "lowerdir=$root,upperdir=$tmp/upper,workdir=$tmp/work" "$tmp/merged" 2> /dev/null; then
  echo "test-wheel: no overlayfs here; copying the root"
  cp -a "$root/." "$tmp/merged/"
fi
mount -t proc proc "$tmp/merged/proc"
mount --rbind /dev "$tmp/merged/dev"
mount --rbind /sys "$tmp/merged/sys"
mkdir -p "$tmp/merged/mnt/share"
mount --bind "$tmp/share" "$tmp/merged/mnt/share"
exec chroot "$tmp/merged" /usr/bin/env -i PATH=/usr/local/bin:/usr/bin:/bin HOME=/root LANG=C.UTF-8 \
  /bin/sh /mnt/share/inside.sh "$wheel"
EOF
echo "test-wheel: installing $(basename "$wheel") into a venv of the clean root and running the demo there"
run_start=$SECONDS
unshare --mount --propagation private sh "$tmp/namespace.sh" "$root" "$tmp" "$(basename "$wheel")" \
  > "$tmp/inside.log" 2>&1 || { cat "$tmp/inside.log" >&2; die "the wheel failed in the clean root"; }
keep=build/wheel/test  # the two runs' results, kept for a look after the run (replaced by the next)
cat "$tmp/inside.log"
echo "test-wheel: clean-root run: $((SECONDS - run_start)) s"

# The developer build on the same data.
echo "test-wheel: the same with the developer build (.venv)"
dev=$tmp/dev
repo=$PWD
(cd "$dev" && "$repo/.venv/bin/bestpick" demo -o "$dev/demo" > "$dev/demo.txt") \
  || die "bestpick demo failed with the developer build (.venv)"
.venv/bin/python -c "$(cat "$share/api.py")" > "$dev/api.json" || die "the API run failed with the developer build"

rm -rf "$keep"
mkdir -p "$keep"
cp -r "$share/out" "$keep/wheel"
cp -r "$dev" "$keep/dev"

# Compared: the ranked picks (every field of every pick), the candidates, the grasp set and the nominal grasps;
# not the timings and the paths, which differ between the two.
"$tools/bin/python" - "$keep/wheel" "$keep/dev" "$share/system-libs.txt" <<'EOF'
import json, os, sys
from pathlib import Path

wheel, dev, system = Path(sys.argv[1]), Path(sys.argv[2]), set(Path(sys.argv[3]).read_text().split())
failures = []


def check(what, ok, detail=""):
    if not ok:
        failures.append(f"{what}{': ' + detail if detail else ''}")


def load(path):
    return json.loads(path.read_text())


def without(record, *keys):
    return {k: v for k, v in record.items() if k not in keys}


def first_difference(a, b, where=""):
    """None when a == b, else where they first differ."""
    if type(a) is not type(b):
        return f"{where}: {a!r} != {b!r}"
    if isinstance(a, dict):
        for key in sorted(set(a) | set(b)):
            if key not in a or key not in b:
                return f"{where}/{key}: only in {'the wheel' if key in a else 'the developer build'}"
            d = first_difference(a[key], b[key], f"{where}/{key}")
            if d:
                return d
        return None
    if isinstance(a, list):
        if len(a) != len(b):
            return f"{where}: {len(a)} entries != {len(b)}"
        for i, (x, y) in enumerate(zip(a, b)):
            d = first_difference(x, y, f"{where}[{i}]")
            if d:
                return d
        return None
    return None if a == b else f"{where}: {a!r} != {b!r}"


def same(what, a, b):
    diff = first_difference(a, b)
    check(what, diff is None, diff or "")


def ranked(picks):
    return [(p["rank"], p["candidate"], p["grasp"], p["Q"], p["clearance_level"]) for p in picks["picks"]]


# bestpick demo
names = ("picks.json", "grasps.json", "nominal_evaluated.json")
for name in names:
    check(f"demo: no {name}", (wheel / "demo" / name).is_file())
if not failures:
    picks_w, picks_d = load(wheel / "demo/picks.json"), load(dev / "demo/picks.json")
    check("demo: no picks", len(picks_w["picks"]) > 0)
    same("demo: the ranked picks differ", ranked(picks_w), ranked(picks_d))
    same("demo: picks.json differs", without(picks_w, "timing", "scene", "grasps"),
         without(picks_d, "timing", "scene", "grasps"))
    for name in names[1:]:  # the grasp set and the nominal grasps, but where the part file lies
        w, d = load(wheel / "demo" / name), load(dev / "demo" / name)
        w["part"], d["part"] = without(w["part"], "path"), without(d["part"], "path")
        same(f"demo: {name} differs", w, d)
pngs = sorted(p.name for p in (wheel / "demo").glob("*.png"))
check("demo: pictures written without matplotlib", not pngs, ", ".join(pngs))
notes = [line for line in (wheel / "demo.txt").read_text().splitlines() if line.startswith("pictures skipped")]
check("demo: no one-line note on the skipped pictures",
      len(notes) == 1 and 'pip install "bestpick[plot]"' in notes[0], repr(notes))

# python -c "import bestpick; ..."
api_w, api_d = load(wheel / "api.json"), load(dev / "api.json")
same("python -c: the results differ", api_w, api_d)
check("python -c: the PNG round trip failed", api_w["png_round_trip"])
check("python -c: the COLLADA tetrahedron (assimp) is not read right", api_w["meshes"]["dae"] == [4, 4, 1.0],
      repr(api_w["meshes"]["dae"]))

# The extension's libraries in the root: from the wheel, or on the policy's list (or the loader itself).
libs = {}
for line in (wheel / "core-libs.txt").read_text().splitlines():
    words = line.split()
    if len(words) >= 3 and words[1] == "=>":
        libs[words[0]] = os.path.normpath(words[2])
    elif words and words[0].startswith("/"):
        libs[Path(words[0]).name] = os.path.normpath(words[0])
missing = sorted(name for name, path in libs.items() if path == "not")
check("the extension's libraries missing in the root", not missing, ", ".join(missing))
bundled = sorted(name for name, path in libs.items() if "/site-packages/bestpick.libs/" in path)
from_root = sorted(name for name, path in libs.items() if name not in bundled and name not in missing)
outside = [name for name in from_root if name not in system and not name.startswith("ld-linux")]
check("the extension loads libraries from the root that are not on the manylinux list", not outside, ", ".join(outside))
check("the extension loads nothing from the wheel's bestpick.libs", bool(bundled))

if failures:
    print("test-wheel: FAILED:\n  " + "\n  ".join(failures))
    sys.exit(1)
installed = sorted((wheel / "pip-list.txt").read_text().split())
top = ", ".join(f"#{r + 1} candidate {c} grasp {g} Q {q:.4f} level {lv}" for r, c, g, q, lv in ranked(picks_w)[:3])
print(f"test-wheel: the clean root's venv holds {' '.join(installed)}")
print(f"test-wheel: demo: the developer build's {len(picks_w['picks'])} ranked picks ({top}, ...), its "
      f"{len(api_w['grasp_Q'])} robust grasps and nominal grasps; pictures skipped with the note")
print("test-wheel: python -c: the same grasp set and picks; PNG and STL/OBJ/PLY round trips, COLLADA through assimp")
print(f"test-wheel: the extension loads {len(bundled)} libraries from the wheel and from the root only "
      f"{', '.join(from_root)}")
EOF
echo "test-wheel: passed in $((SECONDS - start)) s"
