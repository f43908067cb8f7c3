"""An export folder, whatever the format (`appld.io.rosparam`, `appld.io.nav2`): parameter
files and an ``index.yaml`` naming them, every file starting with the format's header
line. Writing refuses to overwrite a file the export did not write, writes each file
atomically, and removes what an earlier export of the same format left that this one
does not write again; reading checks the index's format and version.
"""

from __future__ import annotations

import contextlib
import hashlib
import json
import os
import tempfile
from pathlib import Path

import yaml

INDEX_FILE = "index.yaml"


def open_model(model, model_path=None):
    """(Model, resolved model file path or None, sha256 hex digest) of what an export
    writes out: `model` is a `Model` (with `model_path` naming its file, if any) or a
    model file path. The digest is the file's, or that of the JSON `Model.save` would
    write when there is no file."""
    from appld.model import Model, load_model

    if isinstance(model, (str, os.PathLike)):
        model_path = model
        model = load_model(model)
    elif not isinstance(model, Model):
        raise TypeError(f"model must be an appld Model or a model file path, got {type(model).__name__}")
    if model_path is None:
        digest = hashlib.sha256(json.dumps(model.to_dict(), indent=1, allow_nan=True).encode()).hexdigest()
        return model, None, digest
    model_path = Path(model_path).resolve()
    try:
        digest = hashlib.sha256(model_path.read_bytes()).hexdigest()
    except FileNotFoundError:
        raise ValueError(f"model file {str(model_path)!r} does not exist") from None
    return model, model_path, digest


def prepare_folder(out_dir) -> Path:
    """`out_dir` as a Path, created if missing; a ValueError when it is something else."""
    out_dir = Path(out_dir)
    if out_dir.exists() and not out_dir.is_dir():
        raise ValueError(f"output {str(out_dir)!r} exists and is not a directory")
    out_dir.mkdir(parents=True, exist_ok=True)
    return out_dir


def dump(data) -> str:
    """YAML as the exports write it (keys in order, block style)."""
    return yaml.safe_dump(data, sort_keys=False, default_flow_style=False, allow_unicode=True, width=100)


def is_ours(path: Path, header: str) -> bool:
    """Whether `path` is a file whose first line is `header`."""
    try:
        with open(path, encoding="utf-8", errors="replace") as f:
            return f.readline().rstrip("\n") == header
    except OSError:
        return False


def previous_files(out_dir: Path, header: str, index_format: str, always=()) -> set:
    """Files of an earlier export of `index_format` into `out_dir` (its index, the files
    it lists, and `always`), or the empty set."""
    path = out_dir / INDEX_FILE
    if not path.is_file() or not is_ours(path, header):
        return set()
    try:
        data = yaml.safe_load(path.read_text())
    except (yaml.YAMLError, OSError, UnicodeDecodeError):
        return {INDEX_FILE}
    names = {INDEX_FILE, *always}
    if isinstance(data, dict) and data.get("format") == index_format:
        for e in [data.get("default"), data.get("no_context")] + list(data.get("contexts") or []):
            f = e.get("file") if isinstance(e, dict) else None
            if isinstance(f, str) and f == Path(f).name and f.endswith(".yaml"):
                names.add(f)
    return names


def write_export(out_dir: Path, files: dict, index_text: str, header: str, previous: set) -> None:
    """Writes `files` ({name: text}) and the index into `out_dir`, after checking that none
    of them would replace a file without `header` (a symlink counts as foreign); then
    removes the `previous` export's files this one did not write."""
    for name in list(files) + [INDEX_FILE]:
        path = out_dir / name
        if (path.exists() or path.is_symlink()) and not (
            path.is_file() and not path.is_symlink() and is_ours(path, header)
        ):
            raise ValueError(
                f"{str(path)!r} exists and was not written by appld export; "
                "refusing to overwrite it (choose another directory)"
            )
    for name, text in files.items():
        write_atomic(out_dir / name, text)
    write_atomic(out_dir / INDEX_FILE, index_text)
    for name in previous - set(files) - {INDEX_FILE}:
        path = out_dir / name
        if path.is_file() and is_ours(path, header):
            path.unlink()


def read_index(out_dir, index_format: str, index_version: int, what: str) -> dict:
    """An export's ``index.yaml``; a missing or foreign index is a ValueError (`what` names
    the kind of export in it)."""
    path = Path(out_dir) / INDEX_FILE
    try:
        data = yaml.safe_load(path.read_text())
    except FileNotFoundError:
        raise ValueError(f"{str(path)!r} does not exist") from None
    except yaml.YAMLError as e:
        raise ValueError(f"{str(path)!r} is not valid YAML: {e}") from None
    if not isinstance(data, dict) or data.get("format") != index_format:
        raise ValueError(f"{str(path)!r} is not an APPLD {what} index")
    if data.get("version") != index_version:
        raise ValueError(f"{str(path)!r}: unsupported index version {data.get('version')!r}")
    return data


def write_atomic(path: Path, text: str) -> None:
    """`text` into `path` through a temporary file in the same folder, flushed to disk,
    then renamed; on failure nothing is left behind."""
    fd, tmp = tempfile.mkstemp(prefix=f".{path.name}.", suffix=".tmp", dir=path.parent)
    try:
        with os.fdopen(fd, "w", encoding="utf-8") as f:
            f.write(text)
            f.flush()
            os.fsync(f.fileno())
        os.chmod(tmp, 0o644)
        os.replace(tmp, path)
    except BaseException:
        with contextlib.suppress(OSError):
            os.unlink(tmp)
        raise
