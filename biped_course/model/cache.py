"""The verified disk cache: generated modules and pickles, checked on every read.

One layout for everything the package caches, ``<root>/<kind>/<code>/<entry>/``:
``kind`` names what is cached (``models``: a derivation's generated modules and pickle;
``kernels``: the simulator's kernel compiled just in time), ``code`` the hash of the code
that wrote it (:func:`source_hash` for the models, the kernel template's hash for the
kernels), so new code never reads old entries.  Every file starts with the SHA-256 of
its content; one that was edited, truncated or overwritten (or fails to import) is
rewritten, with one :class:`~biped_course.errors.CacheWarning` naming it.  Each code
folder carries a marker file, and :func:`clear_cache` removes only marked folders: what
the cache wrote, never a user's files that share the root.
"""
from __future__ import annotations

import functools
import hashlib
import importlib.util
import os
import shutil
import sys
import warnings
from pathlib import Path

from ..config import settings
from ..errors import CacheWarning

#: the modules of :mod:`biped_course.model` whose text decides the generated code
#: (the derivation and the printer); the cache and the shipped models are keyed by them
DERIVATION_MODULES = ("codegen", "impact", "kinematics", "lagrange", "symbolic")
#: the name of the marker file in each code folder the cache creates
MARKER = ".biped_course-cache"

_ROOTS = {}


@functools.lru_cache(maxsize=None)
def source_hash():
    """Hash the derivation code, the modules of :data:`DERIVATION_MODULES`.

    Returns
    -------
    str
        The first 12 hex digits of the SHA-1 of the modules' names and contents.
    """
    h = hashlib.sha1()
    here = Path(__file__).parent
    for name in DERIVATION_MODULES:
        h.update(name.encode())
        h.update((here / f"{name}.py").read_bytes())
    return h.hexdigest()[:12]


def model_key(dof, coords, convention, losses=False):
    """Name the cache entry of one model.

    Parameters
    ----------
    dof : int
        Number of links.
    coords : {"shape", "relative"}
        Coordinates of the model.
    convention : {"physical", "thesis"}
        Model convention.
    losses : bool, optional
        The model with joint damping (a model of its own).

    Returns
    -------
    str
        ``"dof{dof}_{coords}_{convention}"``, with ``"_losses"`` appended for the
        model with joint damping.
    """
    return f"dof{dof}_{coords}_{convention}" + ("_losses" if losses else "")


def cache_root():
    """Locate the root of the disk cache.

    ``settings.cache`` (``$BIPED_COURSE_CACHE``), else ``~/.cache/biped_course``.  When
    that folder cannot be written (it lies under a file, or is read-only), a folder in
    the system's temporary directory is used instead, with one
    :class:`~biped_course.errors.CacheWarning`.  Resolved once per process and path.

    Returns
    -------
    pathlib.Path
        The cache root (created).
    """
    wanted = settings.cache or str(Path.home() / ".cache" / "biped_course")
    if wanted not in _ROOTS:
        root = Path(wanted)
        try:
            root.mkdir(parents=True, exist_ok=True)
            probe = root / f".probe.{os.getpid()}"
            probe.write_bytes(b"")
            probe.unlink()
        except OSError as exc:
            import tempfile                          # here: its import costs milliseconds
            fallback = Path(tempfile.gettempdir()) / f"biped_course-cache-{os.getuid()}"
            fallback.mkdir(parents=True, exist_ok=True)
            warnings.warn(f"cannot write the model cache at {wanted} "
                          f"({exc.strerror or exc}); using {fallback}", CacheWarning,
                          stacklevel=2)
            root = fallback
        _ROOTS[wanted] = root
    return _ROOTS[wanted]


def entry_dir(kind, code, entry):
    """Locate one cache entry, marking its code folder as the cache's own.

    Parameters
    ----------
    kind : str
        What is cached: ``"models"`` or ``"kernels"``.
    code : str
        The hash of the code that writes the entry.
    entry : str
        The entry's name (a model's :func:`model_key`, ``"kernel"``).

    Returns
    -------
    pathlib.Path
        ``cache_root() / kind / code / entry`` (created, as is the marker).
    """
    folder = cache_root() / kind / code
    folder.mkdir(parents=True, exist_ok=True)
    marker = folder / MARKER
    if not marker.exists():
        marker.write_text("written by biped_course's cache; removed by "
                          "`python -m biped_course cache --clear`\n")
    path = folder / entry
    path.mkdir(exist_ok=True)
    return path


def cache_dir(key):
    """Locate the cache entry of one model for the current derivation code.

    Parameters
    ----------
    key : str
        The model's name, from :func:`model_key`.

    Returns
    -------
    pathlib.Path
        ``cache_root() / "models" / source_hash() / key`` (created).
    """
    return entry_dir("models", source_hash(), key)


def write_atomic(path, data):
    """Write a file through a temporary file and a rename.

    A reader never sees half a file; the temporary file is removed on failure.  The
    parent folder is created if needed.

    Parameters
    ----------
    path : str or pathlib.Path
        Destination file.
    data : str or bytes
        Contents; bytes are written as they are, str as text.

    Raises
    ------
    OSError
        What the system refused (a full disk, no permission), naming ``path``.
    """
    path = Path(path)
    tmp = path.with_suffix(path.suffix + f".{os.getpid()}.tmp")
    try:
        path.parent.mkdir(parents=True, exist_ok=True)
        if isinstance(data, bytes):
            tmp.write_bytes(data)
        else:
            tmp.write_text(data)
        os.replace(tmp, path)
    except OSError as exc:
        if exc.filename is None:                     # a full disk says no file name
            raise OSError(exc.errno, exc.strerror or str(exc), str(path)) from exc
        raise
    finally:
        tmp.unlink(missing_ok=True)


def check_free_space(folder, nbytes):
    """Refuse, before writing, a write that the disk has no room for.

    Parameters
    ----------
    folder : path
        Where the files go, a folder or a file (its nearest existing parent is asked).
    nbytes : int
        What will be written [bytes].

    Raises
    ------
    OSError
        ``ENOSPC``, naming ``folder``, when less than ``nbytes`` (and 64 kB to spare)
        is free there.
    """
    import errno
    import shutil
    probe = Path(folder)
    while not probe.exists() and probe != probe.parent:
        probe = probe.parent
    free = shutil.disk_usage(probe).free
    if free < nbytes + 65536:
        raise OSError(errno.ENOSPC, f"no space left: {nbytes / 1024:.0f} kB to write, "
                      f"{free / 1024:.0f} kB free", str(folder))


_STAMP = b"# biped_course-sha256: "


def write_verified(path, data):
    """Write a cache file atomically behind a first line with its SHA-256.

    Parameters
    ----------
    path : path
        The file.
    data : str or bytes
        The content; :func:`read_verified` gives it back.
    """
    raw = data.encode() if isinstance(data, str) else data
    write_atomic(path, _STAMP + hashlib.sha256(raw).hexdigest().encode() + b"\n" + raw)


def read_verified(path):
    """Read a cache file written by :func:`write_verified` and check its SHA-256.

    Parameters
    ----------
    path : path
        The file.

    Returns
    -------
    bytes or None
        The content, or None when the file is missing or fails its check (edited,
        truncated, not written by us).
    """
    try:
        blob = Path(path).read_bytes()
    except OSError:
        return None
    head, sep, raw = blob.partition(b"\n")
    if not sep or not head.startswith(_STAMP):
        return None
    return raw if head[len(_STAMP):].decode(errors="replace") == hashlib.sha256(raw).hexdigest() \
        else None


def stale(path, why):
    """Warn that a cache file failed its check and is being rewritten.

    Parameters
    ----------
    path : path
        The file, named in the warning's text.
    why : str
        What was wrong with it.
    """
    warnings.warn(f"cache file {path} failed its check ({why}); regenerating it",
                  CacheWarning, stacklevel=2)


def load_module(path, name=None):
    """Import a generated module from a file.

    A module already imported from the same file is reused.

    Parameters
    ----------
    path : str or pathlib.Path
        The module's file.
    name : str, optional
        Name to register it under in ``sys.modules``; by default one derived from
        the file's folder and stem.

    Returns
    -------
    module
        The imported module.
    """
    path = Path(path)
    name = name or f"biped_course_generated.{path.parent.name}.{path.stem}"
    if name in sys.modules and getattr(sys.modules[name], "__file__", None) == str(path):
        return sys.modules[name]
    spec = importlib.util.spec_from_file_location(name, path)
    mod = importlib.util.module_from_spec(spec)
    spec.loader.exec_module(mod)
    sys.modules[name] = mod
    return mod


def load_verified_module(path, name, make_source):
    """Import a verified generated module, regenerating it when it is bad.

    When the file is missing, fails its check or fails to import, ``make_source()``
    is written there (with one :class:`~biped_course.errors.CacheWarning` naming the
    file, if it was there but bad) and imported.

    Parameters
    ----------
    path : path
        The module's file.
    name : str
        The name to import it under (``sys.modules``).
    make_source : callable
        ``make_source() -> str``, the module's source.

    Returns
    -------
    module
        The imported module.
    """
    path = Path(path)
    problem = None
    if read_verified(path) is None:
        problem = "content changed" if path.exists() else None
    else:
        try:
            return load_module(path, name)
        except Exception as exc:            # noqa: BLE001  (garbage that hashed right)
            problem = f"{type(exc).__name__}: {exc}"
    if problem:
        stale(path, problem)
    write_verified(path, make_source())
    sys.modules.pop(name, None)
    return load_module(path, name)


def cached_modules(key, parts, make_sources):
    """Load the generated modules of one model's cache entry, verified.

    A part that is missing or fails its check is written from ``make_sources()``
    (called at most once, and only when needed).

    Parameters
    ----------
    key : str
        The model's name (:func:`model_key`).
    parts : sequence of str
        The module names, e.g. ("dynamics", "kinematics", "impact").
    make_sources : callable
        ``make_sources() -> dict`` part -> source.

    Returns
    -------
    dict
        Part -> module.
    """
    folder = cache_dir(key)
    made = {}

    def source(part):
        if not made:
            made.update(make_sources())
        return made[part]
    return {p: load_verified_module(folder / f"{p}.py",
                                    f"biped_course_gen.{folder.parent.name}.{folder.name}.{p}",
                                    lambda p=p: source(p))
            for p in parts}


def _code_folders(root):
    """The marked code folders under ``root``: (kind, code folder) pairs."""
    for kind in sorted(p for p in root.iterdir() if p.is_dir()) if root.exists() else []:
        for code in sorted(p for p in kind.iterdir() if p.is_dir()):
            if (code / MARKER).exists():
                yield kind, code


def cache_info(current=None):
    """Describe what the disk cache holds.

    Parameters
    ----------
    current : dict, optional
        Kind -> the code hash of the code now installed (default: the models'
        :func:`source_hash`); an entry of another hash is old.

    Returns
    -------
    dict
        ``root``, the models' current ``code`` hash, and ``entries``: per entry (code
        hash and entry name, in ``model``) the number of files, their total size in
        bytes, and whether it belongs to the current code.
    """
    current = {"models": source_hash(), **(current or {})}
    root = cache_root()
    entries = []
    for kind, code in _code_folders(root):
        for entry in sorted(p for p in code.iterdir() if p.is_dir()):
            files = [f for f in entry.rglob("*") if f.is_file()]
            entries.append({"code": code.name, "model": entry.name, "files": len(files),
                            "bytes": sum(f.stat().st_size for f in files),
                            "current": current.get(kind.name) == code.name})
    return {"root": str(root), "code": source_hash(), "entries": entries}


def clear_cache():
    """Empty the disk cache: remove every code folder the cache wrote, nothing else.

    Returns
    -------
    int
        The number of code folders removed.
    """
    root = cache_root()
    n = 0
    for kind, code in list(_code_folders(root)):
        shutil.rmtree(code)
        n += 1
        if not any(kind.iterdir()):
            kind.rmdir()
    return n
