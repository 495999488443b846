"""ackermann_msgs for rclpy where no package has it: built once with the rosidl generators.

There is no wheel of ackermann_msgs. Where `import ackermann_msgs` fails, the ROS package in
f1exp/ros/interfaces/ackermann_msgs (its two message definitions) is built the way colcon
would build it, `rosidl_generate_interfaces` through CMake, against the ROS installation rclpy
comes from (the `ros` dependency group's wheels, or a sourced /opt/ros/DISTRO), into a cache
folder; later processes only load it. The build needs CMake (the group installs it) and a C and
C++ compiler; it takes about 15 s. `python -m f1exp.ros.rosidl_build` builds it ahead of time.

    F1EXP_CACHE   cache root (default: $XDG_CACHE_HOME/f1exp, else ~/.cache/f1exp)
"""

from __future__ import annotations

import ctypes
import fcntl
import hashlib
import importlib
import os
import shutil
import subprocess
import sys
from pathlib import Path

SOURCE = Path(__file__).resolve().parent / "interfaces" / "ackermann_msgs"
PACKAGE = "ackermann_msgs"
# The C libraries rclpy's Python module needs, in dependency order, with whether each must exist
# (a ROS installation without Fast DDS builds no fastrtps type support). rosidl_typesupport_c
# finds the middleware's type support by library name at run time; a library already loaded
# under that name is the one it gets, so loading them first needs no LD_LIBRARY_PATH.
RUNTIME_LIBRARIES = (
    ("rosidl_generator_c", True),
    ("rosidl_typesupport_fastrtps_c", False),
    ("rosidl_typesupport_introspection_c", False),
    ("rosidl_typesupport_c", True),
    ("rosidl_generator_py", True),
)
BUILD_TIMEOUT_S = 600


class InterfaceBuildError(RuntimeError):
    """ackermann_msgs is neither installed nor buildable here; the message says what is missing."""


def cache_root() -> Path:
    if os.environ.get("F1EXP_CACHE"):
        return Path(os.environ["F1EXP_CACHE"])
    xdg = os.environ.get("XDG_CACHE_HOME")
    return (Path(xdg) if xdg else Path.home() / ".cache") / "f1exp"


def ros_prefixes() -> list[Path]:
    """Install prefixes holding the rosidl generators: sourced ROS first, then this venv's."""
    found = []
    for entry in [*os.environ.get("AMENT_PREFIX_PATH", "").split(os.pathsep), sys.prefix]:
        prefix = Path(entry) if entry else None
        if prefix and (prefix / "share" / "rosidl_default_generators").is_dir():
            if prefix not in found:
                found.append(prefix)
    return found


def build_key(prefixes: list[Path]) -> str:
    """Changes with the message sources, the ROS installation and the Python."""
    h = hashlib.sha256()
    for path in sorted(p for p in SOURCE.rglob("*") if p.is_file()):
        h.update(path.relative_to(SOURCE).as_posix().encode() + path.read_bytes())
    h.update(os.pathsep.join(map(str, prefixes)).encode())
    h.update(sys.version.encode())
    return h.hexdigest()[:16]


def missing_tools() -> list[str]:
    here = Path(sys.executable).parent  # the venv's cmake (dependency group ros)
    found = {
        t: shutil.which(t, path=f"{here}{os.pathsep}{os.environ.get('PATH', '')}")
        for t in ("cmake", "cc", "c++")
    }
    return [tool for tool, path in found.items() if path is None]


def _run(step: str, cmd: list[str], env: dict, log: Path) -> None:
    with log.open("a") as out:
        out.write("$ " + " ".join(cmd) + "\n")
        out.flush()
        done = subprocess.run(
            cmd, env=env, stdout=out, stderr=subprocess.STDOUT, timeout=BUILD_TIMEOUT_S
        )
    if done.returncode != 0:
        tail = "\n".join(log.read_text().splitlines()[-25:])
        raise InterfaceBuildError(f"building {PACKAGE} failed at {step}; log {log}:\n{tail}")


def build(prefixes: list[Path], dest: Path) -> None:
    """Configure, build and install the package into `dest` (through a temporary folder)."""
    work = dest.parent / f"{dest.name}.build-{os.getpid()}"
    shutil.rmtree(work, ignore_errors=True)
    work.mkdir(parents=True)
    env = dict(os.environ)
    bin_dir = str(Path(sys.executable).parent)  # the generators run `python` from PATH
    env["PATH"] = f"{bin_dir}{os.pathsep}{env.get('PATH', '')}"
    env["AMENT_PREFIX_PATH"] = os.pathsep.join(map(str, prefixes))
    cmake = shutil.which("cmake", path=env["PATH"])
    log = work / "build.log"
    _run(
        "configure",
        [
            cmake,
            "-S",
            str(SOURCE),
            "-B",
            str(work / "build"),
            f"-DCMAKE_INSTALL_PREFIX={work / 'install'}",
            f"-DCMAKE_PREFIX_PATH={';'.join(map(str, prefixes))}",
            f"-DPython3_EXECUTABLE={sys.executable}",
            "-DCMAKE_BUILD_TYPE=Release",
            "-DBUILD_TESTING=OFF",
        ],
        env,
        log,
    )
    _run(
        "build",
        [cmake, "--build", str(work / "build"), "--parallel", str(os.cpu_count() or 1)],
        env,
        log,
    )
    _run("install", [cmake, "--install", str(work / "build")], env, log)
    shutil.copy(log, work / "install" / "build.log")
    (work / "install").rename(dest)
    shutil.rmtree(work, ignore_errors=True)


def built_package() -> Path:
    """The install folder of the built package, building it first if no process has yet."""
    prefixes = ros_prefixes()
    if not prefixes:
        raise InterfaceBuildError(
            f"{PACKAGE} is not installed and the rosidl generators to build it are missing: "
            "uv sync --inexact --group ros (or apt install ros-$ROS_DISTRO-ackermann-msgs)"
        )
    dest = cache_root() / "ros_interfaces" / f"{PACKAGE}-{build_key(prefixes)}"
    if dest.is_dir():
        return dest
    missing = missing_tools()
    if missing:
        raise InterfaceBuildError(
            f"{PACKAGE} is not installed and building it needs {', '.join(missing)}: install a "
            "C/C++ compiler (apt install g++) or ros-$ROS_DISTRO-ackermann-msgs"
        )
    dest.parent.mkdir(parents=True, exist_ok=True)
    with open(dest.parent / f"{dest.name}.lock", "w") as lock:
        fcntl.flock(lock, fcntl.LOCK_EX)  # one build; processes started together wait for it
        if not dest.is_dir():
            build(prefixes, dest)
    return dest


def load_ackermann_msgs():
    """The `ackermann_msgs.msg` module: the installed one, else the built one."""
    try:
        return importlib.import_module(f"{PACKAGE}.msg")
    except ImportError:
        pass
    install = built_package()
    for name, required in RUNTIME_LIBRARIES:
        library = install / "lib" / f"lib{PACKAGE}__{name}.so"
        if required or library.exists():
            ctypes.CDLL(str(library), mode=ctypes.RTLD_GLOBAL)
    # lib/python3.X/site-packages (or dist-packages, as Debian's Python lays it out)
    (init,) = install.glob(f"lib*/python3*/*-packages/{PACKAGE}/__init__.py")
    sys.path.insert(0, str(init.parent.parent))
    return importlib.import_module(f"{PACKAGE}.msg")


if __name__ == "__main__":
    print(built_package())
