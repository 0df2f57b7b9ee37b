"""What a catalogue is made of: its parts (a folder of meshes or a CSV of path, unit and name), its grippers and its
parameters, each checked before any work (a bad one is an :class:`bestpick.InputError` naming it)."""

import csv
import hashlib
import io
import json
import re
from dataclasses import dataclass, field
from pathlib import Path

import bestpick

#: The file name extensions a PARTS folder is searched for (the readers of bestpick.Mesh.load: its own for STL, OBJ,
#: PLY and OFF, assimp for the others). Formats that keep the geometry in side files (glTF's .bin) are left out: a
#: part travels to the workers as the bytes of one file.
MESH_SUFFIXES = (".stl", ".obj", ".ply", ".off", ".dae", ".3mf", ".glb", ".fbx", ".3ds")

#: A part's or gripper's name in the catalogue: it names files (grasps/NAME/GRIPPER.json, thumbnails/NAME.png).
_NAME = re.compile(r"^[A-Za-z0-9][A-Za-z0-9._+-]{0,99}$")
_NAME_HELP = "letters, digits and . _ + -, starting with a letter or digit, at most 100 characters"
_UNITS = ("m", "cm", "mm", "inch")


@dataclass(frozen=True)
class Part:
    """A part of the catalogue: its name, its mesh file (absolute path), the unit of the file, where it was listed
    (``parts.csv:3`` or the folder) and the hash of what decides its results (the file's bytes, its unit and its
    format)."""

    name: str
    path: Path
    unit: str
    source: str
    hash: str = field(default="", compare=False)

    @property
    def suffix(self):
        return self.path.suffix.lower()

    def read_bytes(self):
        """The mesh file's bytes (what travels to the workers); InputError when it can no longer be read."""
        try:
            return self.path.read_bytes()
        except OSError as e:
            raise bestpick.InputError(f"{self.source}: cannot read {self.path}: {e.strerror or e}") from None


@dataclass(frozen=True)
class GripperSpec:
    """A gripper of the catalogue: its name there (the file's stem, or ``default``), its file's text (None: the
    built-in default gripper), the gripper's own name and its content hash (what a grasp set records)."""

    name: str
    text: object
    path: object
    gripper_name: str
    hash: str

    def load(self):
        return load_gripper_text(self.text)


def load_gripper_text(text):
    """A Gripper from the text of a gripper file (None: the built-in default one). The core reads grippers from
    files only: the text goes through a temporary one."""
    if text is None:
        return bestpick.Gripper.default()
    import tempfile

    with tempfile.TemporaryDirectory(prefix="bestpick-gripper-") as folder:
        path = Path(folder) / "gripper.json"
        path.write_text(text, encoding="utf-8")
        return bestpick.Gripper.load(str(path))


def _file_hash(path, unit):
    digest = hashlib.sha256()
    digest.update(json.dumps({"unit": unit, "format": path.suffix.lower()}).encode())
    with open(path, "rb") as f:
        for block in iter(lambda: f.read(1 << 20), b""):
            digest.update(block)
    return "sha256:" + digest.hexdigest()


def _check_unit(unit, where):
    if unit not in _UNITS:
        raise bestpick.InputError(f"{where}: unit '{unit}': expected one of {', '.join(_UNITS)}")
    return unit


def _safe_name(stem):
    """A folder file's stem as a catalogue name: characters outside the allowed set become '_'."""
    name = re.sub(r"[^A-Za-z0-9._+-]", "_", stem)[:100]
    if not name or not name[0].isalnum():
        name = "part_" + name
    return name[:100]


def _part(name, path, unit, source):
    try:
        digest = _file_hash(path, unit)
    except OSError as e:
        raise bestpick.InputError(f"{source}: cannot read {path}: {e.strerror or e}") from None
    return Part(name=name, path=path, unit=unit, source=source, hash=digest)


def read_parts(parts, unit="m"):
    """The parts of a catalogue: `parts` is a folder (every mesh file in it, not its sub-folders, by name; each
    named by its stem, characters outside letters, digits and ``._+-`` turned into '_') or a CSV file whose rows
    are ``path,unit,name`` (a first row ``path,unit,name`` is a header; blank rows and rows starting with ``#`` are
    skipped; a relative path is relative to the CSV's folder; an empty unit is `unit`, an empty name the file's
    stem). Returns [Part] sorted by name. Raises InputError naming the folder, or the CSV file and its line, for a
    missing folder or file, a bad unit, a bad or repeated name, or no parts at all."""
    source = Path(parts)
    _check_unit(unit, "--unit")
    if not source.exists():
        raise bestpick.InputError(
            f"{parts}: no such folder or CSV file (PARTS: a folder of meshes or a CSV of path,unit,name rows)"
        )
    found = _read_folder(source, unit) if source.is_dir() else _read_csv(source, unit)
    if not found:
        what = f"no mesh files ({', '.join(MESH_SUFFIXES)})" if source.is_dir() else "no parts (no rows)"
        raise bestpick.InputError(f"{parts}: {what}")
    return sorted(found, key=lambda p: p.name)


def _read_folder(folder, unit):
    parts, names = [], {}
    for path in sorted(folder.iterdir()):
        if path.name.startswith(".") or not path.is_file() or path.suffix.lower() not in MESH_SUFFIXES:
            continue
        name = _safe_name(path.stem)
        if name in names:
            raise bestpick.InputError(
                f"{folder}: {path.name} and {names[name].name} would both be the part "
                f"'{name}': rename one, or list the parts in a CSV with their names"
            )
        names[name] = path
        parts.append(_part(name, path.resolve(), unit, f"{folder}/{path.name}"))
    return parts


def _read_csv(path, unit):
    try:
        text = path.read_bytes().decode("utf-8-sig")
    except UnicodeDecodeError as e:
        raise bestpick.InputError(
            f"{path}: not a UTF-8 text file ({e.reason} at byte {e.start}): expected a CSV of path,unit,name rows"
        ) from None
    except OSError as e:
        raise bestpick.InputError(f"{path}: cannot read it: {e.strerror or e}") from None
    if "\0" in text:
        raise bestpick.InputError(
            f"{path}: not a text file (it holds NUL bytes): expected a CSV of path,unit,name "
            "rows (or give a folder of meshes)"
        )
    parts, lines = [], {}
    reader = csv.reader(io.StringIO(text))
    try:
        rows = [(reader.line_num, row) for row in reader]  # the line a row ends on
    except csv.Error as e:
        raise bestpick.InputError(f"{path}:{reader.line_num}: not a CSV row: {e}") from None
    for number, row in rows:
        cells = [cell.strip() for cell in row]
        where = f"{path}:{number}"
        if not cells or not any(cells) or cells[0].startswith("#"):
            continue
        if number == 1 and [c.lower() for c in cells] == ["path", "unit", "name"]:
            continue
        if len(cells) > 3:
            raise bestpick.InputError(
                f"{where}: {len(cells)} fields: expected path,unit,name (unit and name may be empty)"
            )
        cells += [""] * (3 - len(cells))
        file, row_unit, name = cells
        if not file:
            raise bestpick.InputError(f"{where}: no path (expected path,unit,name)")
        row_unit = _check_unit(row_unit or unit, where)
        mesh = Path(file)
        if not mesh.is_absolute():
            mesh = path.parent / mesh
        if not mesh.is_file():
            raise bestpick.InputError(f"{where}: {file}: no such file" + (" (a folder)" if mesh.is_dir() else ""))
        name = name or _safe_name(mesh.stem)
        if not _NAME.match(name):
            raise bestpick.InputError(f"{where}: name '{name}': expected {_NAME_HELP}")
        if name in lines:
            raise bestpick.InputError(f"{where}: the name '{name}' is also on line {lines[name]}")
        lines[name] = number
        parts.append(_part(name, mesh.resolve(), row_unit, where))
    return parts


def read_grippers(grippers=None):
    """The grippers of a catalogue: gripper files (`grippers`, paths), each named by its file's stem, or the
    built-in default gripper (named ``default``) when there is none. Raises InputError naming the file for a file
    that is not a gripper, and for two that would have the same name."""
    if not grippers:
        gripper = bestpick.Gripper.default()
        return [
            GripperSpec(
                name="default",
                text=None,
                path=None,
                gripper_name=gripper.name,
                hash=bestpick.content_hash(gripper=gripper),
            )
        ]
    specs, names = [], {}
    for given in grippers:
        path = Path(given)
        gripper = bestpick.Gripper.load(str(path))  # InputError naming the file
        try:
            text = path.read_text(encoding="utf-8")
        except (OSError, UnicodeDecodeError) as e:
            raise bestpick.InputError(f"--gripper {given}: cannot read it: {e}") from None
        name = _safe_name(path.stem)
        if name in names:
            raise bestpick.InputError(
                f"--gripper {given}: {names[name]} is also named '{name}' in the catalogue "
                "(grippers are named by their file's stem): rename one"
            )
        names[name] = given
        specs.append(
            GripperSpec(
                name=name,
                text=text,
                path=path.resolve(),
                gripper_name=gripper.name,
                hash=bestpick.content_hash(gripper=gripper),
            )
        )
    return specs


#: The catalogue's one default of its own, as ``bestpick generate``'s: pad contacts, as a real gripper touches.
DEFAULT_OPTIONS = {"contact_model": "pad"}


def generation_options(options=None):
    """Every generation parameter (bestpick.GenerateOptions.parameters()) as a JSON-ready dict name -> value: the
    library's defaults, pad contacts (:data:`DEFAULT_OPTIONS`), then `options` (a dict by name or keyword, or a
    GenerateOptions). Checked by the core (InputError naming the parameter)."""
    described = bestpick.GenerateOptions.parameters()
    values = {p["name"]: p["default"] for p in described}
    values.update(DEFAULT_OPTIONS)
    if isinstance(options, bestpick.GenerateOptions):
        options = {p["name"]: getattr(options, p["name"]) for p in described}
    keywords = {p["keyword"]: p["name"] for p in described}
    for key, value in (options or {}).items():
        name = keywords.get(key, key)
        if name not in values:
            raise bestpick.InputError(
                f"generation option '{key}': unknown (expected one of {', '.join(sorted(values))})"
            )
        values[name] = value
    bestpick.GenerateOptions(**values)  # the core's range checks
    return {name: (float(v) if isinstance(v, float) else v) for name, v in values.items()}


@dataclass(frozen=True)
class PileSettings:
    """The simulated piles of a catalogue: `count` piles per part (0: none) of `parts` copies dropped into the
    default bin with seeds seed, seed + 1, ...; the last `candidates` dropped are the candidates, and a candidate is
    valid when at least one of the part's robust grasps is clear at clearance level 1 (exact meshes and poses)."""

    count: int = 0
    parts: int = 25
    candidates: int = 15
    seed: int = 1

    def check(self):
        for name, low in (("count", 0), ("parts", 1), ("candidates", 1), ("seed", 0)):
            value = getattr(self, name)
            if isinstance(value, bool) or not isinstance(value, int) or value < low:
                raise bestpick.InputError(f"piles: {name} must be an integer >= {low}, got {value!r}")
        if self.count and self.candidates > self.parts:
            raise bestpick.InputError(
                f"piles: {self.candidates} candidates of {self.parts} parts: expected at most "
                "as many candidates as parts"
            )
        return self

    @property
    def seeds(self):
        return list(range(self.seed, self.seed + self.count))

    @property
    def candidate_indices(self):
        return list(range(self.parts - self.candidates, self.parts))

    def to_json(self):
        return {
            "count": self.count,
            "parts": self.parts,
            "candidates": self.candidates,
            "seed": self.seed,
            "bin": "default (0.40 x 0.30 x 0.12 m walled bin)",
            "clearance_level": 1,
            "grasps": "every robust grasp",
        }
