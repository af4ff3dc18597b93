"""URDF and xacro robot descriptions: :func:`load_urdf` (also :meth:`racingline.Robot.from_urdf`).

A ``.urdf`` file is read by the core (urdf-rs); a ``.xacro`` file is first expanded with the PyPI ``xacro``
package when it is installed (``pip install 'racingline[xacro]'``), its ``$(find PKG)`` resolved against the
same package path as ``package://`` mesh names. The robot's model (OPW or UR) is detected from the chain and
verified by FK (docs/robots.md).
"""

from __future__ import annotations

import os
import tempfile
from pathlib import Path
from typing import Optional, Sequence, Union

from . import _core
from ._core import InvalidInputError

_Path = Union[str, "os.PathLike[str]"]


def package_dirs(package_path: Sequence[_Path] = ()) -> list:
    """The user's package folders, then those of ``ROS_PACKAGE_PATH``."""
    dirs = [os.fspath(p) for p in package_path]
    dirs += [d for d in os.environ.get("ROS_PACKAGE_PATH", "").split(os.pathsep) if d]
    return dirs


def _find_package(name: str, dirs: Sequence[str]) -> str:
    for d in dirs:
        for cand in (Path(d) / name, Path(d)):
            if cand.name == name and cand.is_dir():
                return str(cand)
    raise InvalidInputError(f"package {name} not found in the package path ({', '.join(dirs) or 'empty'})")


def expand_xacro(path: _Path, package_path: Sequence[_Path] = ()) -> str:
    """The URDF text of a xacro file.

    Raises
    ------
    InvalidInputError
        When the ``xacro`` package is not installed, or the file does not expand (one line naming it).
    """
    try:
        import xacro  # type: ignore
        from xacro import substitution_args  # type: ignore
    except ImportError:
        raise InvalidInputError(f"{os.fspath(path)}: reading .xacro needs the xacro package: "
                                "pip install 'racingline[xacro]' (or expand it: xacro FILE > FILE.urdf)") from None
    dirs = package_dirs(package_path)
    saved = substitution_args._eval_find
    substitution_args._eval_find = lambda pkg: _find_package(pkg, dirs)
    try:
        doc = xacro.process_file(os.fspath(path))
        return doc.toprettyxml(indent="  ")
    except InvalidInputError:
        raise
    except Exception as e:  # xacro raises its own and XML errors
        msg = " ".join(str(e).split())
        raise InvalidInputError(f"{os.fspath(path)}: xacro: {msg}") from None
    finally:
        substitution_args._eval_find = saved


def load_urdf(path: _Path, package_path: Sequence[_Path] = (), base_link: Optional[str] = None,
              tip_link: Optional[str] = None, joint_limits: Optional[_Path] = None) -> "_core.Robot":
    """The core robot of a URDF (or xacro) file; see :meth:`racingline.Robot.from_urdf`."""
    p = os.fspath(path)
    pkgs = [os.fspath(d) for d in package_path]
    limits = os.fspath(joint_limits) if joint_limits is not None else None
    if not p.lower().endswith(".xacro"):
        return _core.Robot.from_urdf(p, pkgs, base_link, tip_link, limits)
    text = expand_xacro(p, pkgs)
    # Written beside nothing the user owns: relative mesh names in a xacro are resolved from its folder by
    # turning them into file:// names first is not attempted; ROS descriptions use package:// names.
    with tempfile.TemporaryDirectory() as tmp:
        out = Path(tmp) / (Path(p).stem + ".urdf")
        out.write_text(text, encoding="utf-8")
        return _core.Robot.from_urdf(str(out), pkgs, base_link, tip_link, limits)
