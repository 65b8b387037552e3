"""The grading kernel's confinement: Landlock (Linux >= 5.13) keeps its writes in a throwaway folder."""
from __future__ import annotations

import os
import sys


# Landlock (Linux >= 5.13), the kernel's write confinement
_LL_CREATE, _LL_ADD_RULE, _LL_RESTRICT = 444, 445, 446   # the syscalls, on every arch
_LL_WRITE = (1 << 1 | 1 << 4 | 1 << 5 | 1 << 6 | 1 << 7 | 1 << 8 | 1 << 9 | 1 << 10
             | 1 << 11 | 1 << 12)          # write file, remove dir/file, make char/dir/reg/
#                                          # sock/fifo/block/sym (ABI 1)
_LL_REFER, _LL_TRUNCATE = 1 << 13, 1 << 14    # ABI 2, ABI 3
_LL_SCOPE_SIGNAL = 1 << 1                     # ABI 6: no signal to a process outside
_PR_SET_NO_NEW_PRIVS = 38
_LANDLOCK = {}


def _libc():
    import ctypes
    return ctypes.CDLL(None, use_errno=True)


def confinement_available():
    """Whether the kernel's file writes can be confined (Landlock, Linux 5.13 or later).

    Returns
    -------
    bool
        True when :func:`grade_notebook` will let the kernel write only in its throwaway
        folder (and, with Landlock ABI 6, signal no process outside its own).
    """
    if "abi" not in _LANDLOCK:
        abi = 0
        if sys.platform.startswith("linux"):
            try:
                import ctypes
                L = ctypes.c_long
                abi = max(0, int(_libc().syscall(L(_LL_CREATE), None, L(0), L(1))))  # version
            except (OSError, AttributeError):
                abi = 0
        _LANDLOCK["abi"] = abi
    return _LANDLOCK["abi"] >= 1


def _confinement(writable):
    """A ``preexec_fn`` that lets the process write only beneath ``writable`` (Landlock).

    Everything is prepared here, in the grader; the child only makes the system calls.
    A failure raises in the child, so the kernel does not start (no silent fallback)."""
    import ctypes
    import struct
    abi = _LANDLOCK["abi"]
    access = _LL_WRITE | (_LL_REFER if abi >= 2 else 0) | (_LL_TRUNCATE if abi >= 3 else 0)
    scoped = _LL_SCOPE_SIGNAL if abi >= 6 else 0
    ruleset = ctypes.create_string_buffer(struct.pack("=QQQ", access, 0, scoped), 24)
    size = 24 if abi >= 6 else (16 if abi >= 4 else 8)
    paths = [os.fsencode(str(p)) for p in writable]
    libc = _libc()
    L = ctypes.c_long                          # syscall() and prctl() are variadic
    O_PATH = getattr(os, "O_PATH", 0o10000000)

    def confine():
        if libc.prctl(ctypes.c_int(_PR_SET_NO_NEW_PRIVS), L(1), L(0), L(0), L(0)) != 0:
            raise OSError(ctypes.get_errno(), "prctl(PR_SET_NO_NEW_PRIVS)")
        fd = libc.syscall(L(_LL_CREATE), ruleset, L(size), L(0))
        if fd < 0:
            raise OSError(ctypes.get_errno(), "landlock_create_ruleset")
        for path in paths:
            parent = os.open(path, O_PATH | os.O_CLOEXEC)
            rule = ctypes.create_string_buffer(struct.pack("=Qi", access, parent), 12)
            ok = libc.syscall(L(_LL_ADD_RULE), L(fd), L(1), rule, L(0))  # PATH_BENEATH
            os.close(parent)
            if ok != 0:
                raise OSError(ctypes.get_errno(), f"landlock_add_rule {path!r}")
        if libc.syscall(L(_LL_RESTRICT), L(fd), L(0)) != 0:
            raise OSError(ctypes.get_errno(), "landlock_restrict_self")
        os.close(fd)
    return confine
