"""The checks' shared feedback: the verdict line, reading an answer, calling the student's function.

Every check prints one verdict line, starting with :data:`OK` or :data:`NO`, and returns
True or False.  A check that grades a function calls it through :func:`_call` only, so
that a stub, a non-function or an error inside the student's code always gives the same
kind of line: the function's name and what it raised.
"""
from __future__ import annotations

import numpy as np

#: the marks that open a verdict line: right, wrong
OK, NO = "\u2714", "\u2718"
_WORDS = {2: "two", 3: "three", 4: "four"}


def _report(ok, msg):
    """Print the verdict line and return the verdict as a bool."""
    print(f"{OK if ok else NO} {msg}")
    return bool(ok)


def _short(value, limit=80):
    """``repr(value)``, cut to ``limit`` characters for a feedback line."""
    text = repr(value)
    return text if len(text) <= limit else text[:limit - 3] + "..."


def _call(fn, name, *args, where=""):
    """Call the student's function: (result, None), or (None, False) after a feedback line.

    The line names the function (``name``, as the exercise calls it) and says what went
    wrong: not a function, not implemented yet (the stub's ``NotImplementedError``), or
    the exception it raised, with ``where`` (the case) appended.
    """
    if not callable(fn):
        return None, _report(False, f"{name} must be a function: pass the function itself, "
                                    f"not {_short(fn)}")
    try:
        return fn(*args), None
    except NotImplementedError:
        return None, _report(False, f"{name} is not implemented yet: write its body (it "
                                    "raises NotImplementedError)")
    except Exception as e:                  # noqa: BLE001 -- the student's code, any error
        return None, _report(False, f"{name} raised {type(e).__name__}: {e}"
                                    + (f" ({where})" if where else ""))


def _unpack(value, n, name, form):
    """The n things a function returned: (tuple, None), or (None, False) after a line.

    ``form`` shows what the function should return, e.g. ``"(D, G)"``.
    """
    try:
        items = tuple(value)
    except TypeError:
        items = None
    if items is None or len(items) != n:
        return None, _report(False, f"{name} must return {_WORDS.get(n, n)} things, {form}, "
                                    f"got {_short(value)}")
    return items, None


def _array(answer, shape, name, reshape=False):
    """(array, None), or (None, False) after telling the student what is wrong.

    With ``reshape``, an answer with the right number of entries in another shape (a row
    for a column, say) is accepted and reshaped.
    """
    try:
        a = np.asarray(answer, dtype=float)
    except (TypeError, ValueError):
        return None, _report(False, f"{name} must be numbers, got {_short(answer)}")
    if reshape and a.shape != shape and a.size == int(np.prod(shape)):
        a = a.reshape(shape)
    if a.shape != shape:
        return None, _report(False, f"{name} has shape {a.shape}, expected {shape}")
    if not np.all(np.isfinite(a)):
        return None, _report(False, f"{name} contains NaN or inf")
    return a, None


def _scalar(answer, name, kind=float, finite=True):
    """(value, None), or (None, False) after telling the student what is wrong.

    A one-entry array counts as its entry; ``finite=False`` lets inf and NaN through
    (for a check that explains them itself).
    """
    if isinstance(answer, np.ndarray) and answer.size == 1:
        answer = answer.ravel()[0]
    try:
        v = kind(answer)
    except (TypeError, ValueError):
        kind_name = "a whole number" if kind is int else "a number"
        return None, _report(False, f"{name} must be {kind_name}, got {_short(answer)}")
    if finite and not np.isfinite(v):
        return None, _report(False, f"{name} must be finite, got {_short(answer)}")
    return v, None


def _check_scalar(answer, name, ref, tol, right, wrong):
    """Compare a number with the reference; ``right``/``wrong`` are the messages."""
    v, bad = _scalar(answer, name)
    if v is None:
        return bad
    return _report(True, right) if abs(v - ref) < tol else _report(False, wrong)


def _angles_equal(a, b, tol):
    """Whether two sets of angles agree modulo 2 pi, to ``tol`` [rad]."""
    return np.abs(np.angle(np.exp(1j * (np.asarray(a) - np.asarray(b))))).max() < tol
