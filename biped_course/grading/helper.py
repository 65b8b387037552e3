"""The grader's own code in the student's kernel: what it records first and puts back before every test."""
from __future__ import annotations

from .sources import is_solution


#: display's machinery, which change their own functions as they run)
_UNRESTORED = frozenset({
    "IPython", "ipykernel", "ipywidgets", "matplotlib", "matplotlib_inline", "mpl_toolkits",
    "zmq", "tornado", "traitlets", "jupyter_client", "jupyter_core", "comm", "debugpy",
    "asyncio", "threading", "sys", "os", "signal", "importlib", "pytest", "_pytest"})
#: always restored, when loaded: the numerics every check relies on
_RESTORED = frozenset({"builtins", "math", "cmath", "numpy"})
#: the course's own package: its constants are restored too, not only its functions
_OWN = __name__.partition(".")[0]



# The grader's helper in the kernel.  Its first cell runs this (before any student cell):
# it imports what the instructor's source imports and records the modules, functions and
# classes the tests rely on; before each test cell, ``before`` puts them back as they were,
# and the test cell's last statement, ``after``, writes the cell's token.
_HELPER = r'''
import builtins as _builtins
import functools as _functools
import importlib as _importlib
import sys as _sys
import types as _types

_MISSING = object()
_KINDS = (_types.ModuleType, type, property, staticmethod, classmethod,
          _functools.cached_property)
_CONSTANTS = (bool, int, float, complex, str, bytes, tuple, frozenset)
_SHELL = ("showtraceback", "_showtraceback", "showsyntaxerror", "showindentationerror",
          "CustomTB", "custom_exceptions", "InteractiveTB", "SyntaxTB", "run_cell",
          "run_cell_async", "run_code", "run_ast_nodes", "transform_cell")


def _restorable(value, own):
    if isinstance(value, _KINDS) or callable(value):
        return True
    return own and type(value) in _CONSTANTS


def _wrapped(value):
    try:
        return object.__getattribute__(value, "__wrapped__")
    except Exception:
        return None


def _functions(value):
    if isinstance(value, (staticmethod, classmethod)):
        value = value.__func__
    if isinstance(value, property):
        starts = [value.fget, value.fset, value.fdel]
    elif isinstance(value, (type, _types.ModuleType)):
        return []
    else:
        starts = [value]
    out = []
    for f in starts:
        for _ in range(8):
            if f is None:
                break
            if isinstance(f, _types.FunctionType):
                out.append(f)
            f = _wrapped(f)
    return out


class Helper(_types.ModuleType):
    def __init__(self, key, imports, packages, own):
        super().__init__(key)
        self.bindings = {}
        for alias, module, attr in imports:
            try:
                value = _importlib.import_module(module)
                if attr is not None:
                    try:
                        value = getattr(value, attr)
                    except AttributeError:
                        value = _importlib.import_module(module + "." + attr)
            except Exception:
                continue                      # the notebook's own import will fail as well
            if alias is not None:
                self.bindings[alias] = value
        self.modules = {name: m for name, m in list(_sys.modules.items())
                        if isinstance(m, _types.ModuleType)
                        and name.partition(".")[0] in packages}
        self.slots, self.lazy, self.classes, self.class_keys, self.functions = [], [], [], [], []
        classes, functions = {}, {}
        for name, m in self.modules.items():
            mine = name.partition(".")[0] == own
            d = m.__dict__
            for k, v in list(d.items()):
                if not _restorable(v, mine):
                    continue
                self.slots.append((d, k, v))
                if isinstance(v, type) and getattr(v, "__module__", None) == name \
                        and not v.__flags__ & (1 << 8):        # not an immutable type
                    classes[id(v)] = (v, mine)
                for f in _functions(v):
                    functions[id(f)] = f
            if "__getattr__" in d:
                self.lazy.append((m, frozenset(d)))
        for c, mine in classes.values():
            d = dict(c.__dict__)
            self.class_keys.append((c, frozenset(d)))
            for k, v in d.items():
                if _restorable(v, mine):
                    self.classes.append((c, k, v))
                    for f in _functions(v):
                        functions[id(f)] = f
        for f in functions.values():
            cells = []
            for cell in f.__closure__ or ():
                try:
                    v = cell.cell_contents
                except ValueError:
                    continue
                if isinstance(v, _KINDS) or callable(v):
                    cells.append((cell, v))
            kw = f.__kwdefaults__
            self.functions.append((f, f.__code__, f.__defaults__, kw, dict(kw or {}), cells))
        from IPython import get_ipython
        self.shell = shell = get_ipython()
        self.shell_attrs = {n: shell.__dict__[n] for n in _SHELL if n in shell.__dict__}
        self.streams = (_sys.stdout, _sys.stderr, _sys.displayhook)
        self.events = {k: list(v) for k, v in shell.events.callbacks.items()}
        tm = shell.input_transformer_manager
        self.lists = [(lst, list(lst)) for lst in (
            shell.ast_transformers, shell.input_transformers_post, tm.cleanup_transforms,
            tm.line_transforms, tm.token_transformers)]

    def before(self, g):
        """Undo what the student's cells did to what the test relies on."""
        _sys.settrace(None)
        _sys.setprofile(None)
        sys_modules = _sys.modules
        for name, m in self.modules.items():
            if sys_modules.get(name) is not m:
                sys_modules[name] = m
        for d, k, v in self.slots:
            if d.get(k, _MISSING) is not v:
                d[k] = v
        for m, keys in self.lazy:
            d = m.__dict__
            for k in [k for k in d if k not in keys]:
                v = d[k]
                if isinstance(v, _types.ModuleType):
                    sub = sys_modules.get(m.__name__ + "." + k)
                    if sub is not None and sub is not v:
                        d[k] = sub
                else:
                    del d[k]                         # a lazy name: __getattr__ finds it again
        for c, k, v in self.classes:
            if c.__dict__.get(k, _MISSING) is not v:
                try:
                    setattr(c, k, v)
                except (TypeError, AttributeError):
                    pass
        for c, keys in self.class_keys:
            for k in [k for k in c.__dict__ if k not in keys]:
                v = c.__dict__[k]
                if isinstance(v, _KINDS) or callable(v):
                    try:
                        delattr(c, k)
                    except (TypeError, AttributeError):
                        pass
        for f, code, defaults, kw, kw_items, cells in self.functions:
            if f.__code__ is not code:
                f.__code__ = code
            if f.__defaults__ is not defaults:
                f.__defaults__ = defaults
            now = f.__kwdefaults__
            if now is not kw or (kw is not None and (len(kw) != len(kw_items) or any(
                    kw.get(k, _MISSING) is not v for k, v in kw_items.items()))):
                if kw is not None:
                    kw.clear()
                    kw.update(kw_items)
                f.__kwdefaults__ = kw
            for cell, v in cells:
                try:
                    same = cell.cell_contents is v
                except ValueError:
                    same = False
                if not same:
                    cell.cell_contents = v
        g["__builtins__"] = _builtins
        g.update(self.bindings)
        _sys.stdout, _sys.stderr, _sys.displayhook = self.streams
        shell = self.shell
        for n in _SHELL:
            if n in self.shell_attrs:
                shell.__dict__[n] = self.shell_attrs[n]
            else:
                shell.__dict__.pop(n, None)
        for k, v in self.events.items():
            shell.events.callbacks.setdefault(k, [])[:] = v
        for lst, items in self.lists:
            lst[:] = items

    def after(self, token):
        """The cell's last statement: its token, on the kernel's own stdout."""
        out = self.streams[0]
        out.write("\n" + token + "\n")
        out.flush()


_sys.modules[_KEY] = Helper(_KEY, _IMPORTS, frozenset(_PACKAGES), _OWN)
_sys.modules[_KEY].after(_TOKEN)
'''


def _parse(source):
    """The AST of a code cell, with IPython's magics and shell lines left out (or None)."""
    import ast
    lines = [ln for ln in source.splitlines() if not ln.lstrip().startswith(("%", "!"))]
    try:
        return ast.parse("\n".join(lines))
    except (SyntaxError, ValueError):
        return None


def _source_imports(src):
    """What the instructor's source imports (outside the solution cells), for the helper.

    Returns
    -------
    list of (alias or None, module, attribute or None)
        Every module the source imports, to load before any student cell; with an alias,
        a name the test cells use that the grader binds again before every test (only
        names that the source binds by one import and by nothing else: never a name a
        solution cell binds, which is the student's).
    """
    import ast
    loads, targets, assigned = [], {}, set()

    def visit(node, solution):
        if isinstance(node, (ast.Import, ast.ImportFrom)) and solution:
            assigned.update(a.asname or a.name.partition(".")[0] for a in node.names)
            return
        if isinstance(node, ast.Import):
            for a in node.names:
                loads.append((None, a.name, None))
                if a.asname:
                    targets.setdefault(a.asname, set()).add((a.name, None))
                else:
                    top = a.name.partition(".")[0]
                    targets.setdefault(top, set()).add((top, None))
            return
        if isinstance(node, ast.ImportFrom):
            if node.level == 0 and node.module:
                for a in node.names:
                    if a.name != "*":
                        loads.append((None, node.module, a.name))
                        targets.setdefault(a.asname or a.name, set()).add((node.module, a.name))
            return
        if isinstance(node, (ast.FunctionDef, ast.AsyncFunctionDef, ast.ClassDef)):
            assigned.add(node.name)
            return                                  # their bodies bind local names
        if isinstance(node, ast.Lambda):
            return
        if isinstance(node, ast.Name) and isinstance(node.ctx, (ast.Store, ast.Del)):
            assigned.add(node.id)
        if isinstance(node, ast.ExceptHandler) and node.name:
            assigned.add(node.name)
        if isinstance(node, (ast.Global, ast.Nonlocal)):
            assigned.update(node.names)
        for child in ast.iter_child_nodes(node):
            visit(child, solution)

    for cell in src.cells:
        if cell.get("cell_type") == "code":
            tree = _parse(cell.source)
            if tree is not None:
                visit(tree, is_solution(cell))
    out = list(dict.fromkeys(loads))
    for alias, ts in targets.items():
        if len(ts) == 1 and alias not in assigned:
            module, attr = next(iter(ts))
            out.append((alias, module, attr))
    return out


def _setup_cell(key, token, imports):
    """The grader's first cell: the helper, run in a namespace of its own."""
    packages = sorted(({m.partition(".")[0] for _, m, _ in imports} | _RESTORED) - _UNRESTORED)
    names = {"__name__": "_biped_course_grader", "_KEY": key, "_TOKEN": token,
             "_IMPORTS": imports, "_PACKAGES": packages, "_OWN": _OWN}
    return f"exec(compile({_HELPER!r}, '<biped_course.grading>', 'exec'), {names!r})\n"


def _test_source(key, token, source):
    """A test cell as the grader runs it: the helper's ``before``, the instructor's test,
    then the token, the last thing the cell does (the student's code cannot know it)."""
    get = f"import sys as _biped_sys; _biped_sys.modules[{key!r}]"
    return (f"{get}.before(globals()); del _biped_sys\n{source.rstrip()}\n"
            f"{get}.after({token!r}); del _biped_sys\n")
