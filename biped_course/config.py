"""The package's settings: one object, read from the environment once, at import.

Every ``BIPED_COURSE_*`` variable is read here and nowhere else (the kernel template,
which is copied out of the package to be compiled, reads ``BIPED_COURSE_NO_NUMBA``
itself).  Code reads :data:`settings`; a test or a notebook changes it in place or for a
block with :meth:`Settings.override`; :meth:`Settings.environ` hands it to a child
process, which reads it back from its environment.

==================  ===========================  =========================================
attribute           variable                     meaning
==================  ===========================  =========================================
``fast``            ``BIPED_COURSE_FAST=1``      notebooks shorten horizons, never checks
``cache``           ``BIPED_COURSE_CACHE``       the disk cache's root (default
                                                 ``~/.cache/biped_course``)
``kernel``          ``BIPED_COURSE_KERNEL``      ``auto`` (numpy while numba compiles in
                                                 the background), ``wait``, ``python``
``no_aot``          ``BIPED_COURSE_NO_AOT``      ignore the kernel compiled at install
``no_numba``        ``BIPED_COURSE_NO_NUMBA``    run the kernel as plain Python
``no_shipped``      ``BIPED_COURSE_NO_SHIPPED``  derive every model, never copy a shipped one
==================  ===========================  =========================================
"""
from __future__ import annotations

import os
from contextlib import contextmanager
from dataclasses import dataclass, fields

#: attribute -> environment variable
VARIABLES = {"fast": "BIPED_COURSE_FAST", "cache": "BIPED_COURSE_CACHE",
             "kernel": "BIPED_COURSE_KERNEL", "no_aot": "BIPED_COURSE_NO_AOT",
             "no_numba": "BIPED_COURSE_NO_NUMBA", "no_shipped": "BIPED_COURSE_NO_SHIPPED"}


@dataclass
class Settings:
    """The package's settings (the table in :mod:`biped_course.config`).

    Parameters
    ----------
    fast : bool
        Notebooks shorten horizons (``BIPED_COURSE_FAST=1``).
    cache : str
        The disk cache's root; empty for ``~/.cache/biped_course``.
    kernel : {"auto", "wait", "python"}
        How walks get the compiled kernel.
    no_aot, no_numba, no_shipped : bool
        Ignore the kernel compiled at install; run the kernel as plain Python; derive
        every model instead of copying a shipped one.
    """

    fast: bool = False
    cache: str = ""
    kernel: str = "auto"
    no_aot: bool = False
    no_numba: bool = False
    no_shipped: bool = False

    @classmethod
    def from_environ(cls, environ=None):
        """Read the settings from an environment.

        Parameters
        ----------
        environ : mapping, optional
            The variables; ``os.environ`` by default.

        Returns
        -------
        Settings
            ``fast`` is true for ``BIPED_COURSE_FAST=1``; the ``no_*`` switches for any
            non-empty value; ``cache`` and ``kernel`` are taken as written (the kernel's
            mode is checked where it is used).
        """
        env = os.environ if environ is None else environ
        get = {a: env.get(v, "") for a, v in VARIABLES.items()}
        return cls(fast=get["fast"] == "1", cache=get["cache"],
                   kernel=get["kernel"] or "auto", no_aot=bool(get["no_aot"]),
                   no_numba=bool(get["no_numba"]), no_shipped=bool(get["no_shipped"]))

    def environ(self, base=None):
        """These settings as environment variables, for a child process.

        Parameters
        ----------
        base : mapping, optional
            The environment to start from; ``os.environ`` by default.

        Returns
        -------
        dict
            ``base`` with every ``BIPED_COURSE_*`` variable set from these settings
            (an off switch or an empty value removes the variable).
        """
        env = dict(os.environ if base is None else base)
        for f in fields(self):
            value = getattr(self, f.name)
            text = ("1" if value else "") if isinstance(value, bool) else str(value)
            if f.name == "kernel" and text == "auto":
                text = ""
            if text:
                env[VARIABLES[f.name]] = text
            else:
                env.pop(VARIABLES[f.name], None)
        return env

    @contextmanager
    def override(self, **changes):
        """Change some settings for the duration of a ``with`` block.

        Parameters
        ----------
        **changes
            Attribute -> value.

        Yields
        ------
        Settings
            This object, changed until the block ends.

        Raises
        ------
        AttributeError
            For a name that is not a setting.
        """
        names = {f.name for f in fields(self)}
        unknown = sorted(set(changes) - names)
        if unknown:
            raise AttributeError(f"no such setting: {', '.join(unknown)} (settings: "
                                 f"{', '.join(sorted(names))})")
        old = {k: getattr(self, k) for k in changes}
        for k, v in changes.items():
            setattr(self, k, v)
        try:
            yield self
        finally:
            for k, v in old.items():
                setattr(self, k, v)


#: the settings in force, read from the environment when the package was imported
settings = Settings.from_environ()


def course_source(source=None, package_dir=None):
    """The course's repository, where the instructor's tools read the notebooks.

    Parameters
    ----------
    source : path, optional
        Given (``--source``): used as it is.
    package_dir : path, optional
        Where the package lives; by default this package's folder.  A source checkout
        (an editable install) has the course's ``notebooks/`` beside it.

    Returns
    -------
    pathlib.Path
        ``source``, else the checkout the package was loaded from.

    Raises
    ------
    BipedCourseError
        When no source is given and the package is installed away from a checkout (no
        ``notebooks/`` beside it): the site, the release and the grader need one.
    """
    from pathlib import Path

    from .errors import BipedCourseError
    if source is not None:
        return Path(source).resolve()
    root = Path(package_dir or Path(__file__).parent).resolve().parent
    if not (root / "notebooks").is_dir():
        raise BipedCourseError(
            f"the package is installed at {root} without the course's notebooks: pass the "
            "course's repository with --source DIR (or source= in Python)")
    return root
