"""Compile the simulator's kernel ahead of time when the package is installed.

Everything else about the package is in ``pyproject.toml``.  The one extension module,
``biped_course.sim._kernel_aot_<hash>``, is not built from C sources: numba.pycc compiles
it from ``biped_course/sim/kernel_template.py`` (see ``biped_course/sim/aot.py``).  When
that fails, the install still succeeds and the kernel compiles on first use instead.
"""
import importlib.util
import sys
from pathlib import Path

from setuptools import Extension, setup
from setuptools.command.build_ext import build_ext

HERE = Path(__file__).resolve().parent
_spec = importlib.util.spec_from_file_location("_biped_course_aot",
                                               HERE / "biped_course" / "sim" / "aot.py")
aot = importlib.util.module_from_spec(_spec)
_spec.loader.exec_module(aot)


class BuildKernel(build_ext):
    """build_ext for the numba.pycc kernel (a failure is reported, not raised)."""

    def build_extension(self, ext):
        target = Path(self.get_ext_fullpath(ext.name))
        try:
            aot.build(target.parent, ext.name.rsplit(".", 1)[1],
                      log=lambda line: print(line, file=sys.stderr))
        except Exception as exc:                       # noqa: BLE001
            print(f"biped_course: the kernel was not compiled ahead of time ({exc}); "
                  "it compiles on first use instead", file=sys.stderr)

    def get_outputs(self):
        return [p for p in super().get_outputs() if Path(p).exists()]


setup(ext_modules=[Extension(f"biped_course.sim.{aot.module_name()}", sources=[])],
      cmdclass={"build_ext": BuildKernel})
