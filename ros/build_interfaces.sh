#!/bin/sh
# Build and install the artiplan_interfaces ROS 2 package into a Python venv, from the
# PyPI ROS 2 wheels alone (no colcon, no system ROS): `build_interfaces.sh VENV`.
#
# The wheels' *__rosidl_generator_pyExport.cmake files name the wheel builder's Python
# (/opt/python/cp311-cp311/...) as include directories; CMake refuses a missing include
# directory, so they are pointed at this venv's Python and numpy first.
set -eu
VENV=$(cd "$1" && pwd)
HERE=$(cd "$(dirname "$0")" && pwd)
PY="$VENV/bin/python"
BUILD="$VENV/build/artiplan_interfaces"
# From scratch each time (it runs only when the interface files change): a build directory
# left by a copy of the repository elsewhere would name another source and stop CMake.
rm -rf "$BUILD"
mkdir -p "$VENV/build"

PY_INCLUDE=$("$PY" -c 'import sysconfig; print(sysconfig.get_paths()["include"])')
NP_INCLUDE=$("$PY" -c 'import numpy; print(numpy.get_include())')
for f in $(grep -l '/opt/python/cp311-cp311/' "$VENV"/share/*/cmake/*Export.cmake 2>/dev/null || true); do
  sed -i -e "s#/opt/python/cp311-cp311/include/python3.11#$PY_INCLUDE#g" \
         -e "s#/opt/python/cp311-cp311/lib/python3.11/site-packages/numpy/_core/include#$NP_INCLUDE#g" "$f"
done

# The ament CMake modules and rosidl generators run Python: the venv's, with its packages.
PATH="$VENV/bin:$PATH"
export PATH
cmake -S "$HERE/artiplan_interfaces" -B "$BUILD" -DCMAKE_BUILD_TYPE=Release \
  -DCMAKE_INSTALL_PREFIX="$VENV" -DCMAKE_PREFIX_PATH="$VENV" \
  -DPython3_EXECUTABLE="$PY" -DPython3_FIND_VIRTUALENV=ONLY -DBUILD_TESTING=OFF >"$BUILD.log" 2>&1 \
  || { tail -30 "$BUILD.log"; exit 1; }
cmake --build "$BUILD" -j 2 >>"$BUILD.log" 2>&1 || { tail -30 "$BUILD.log"; exit 1; }
cmake --install "$BUILD" >>"$BUILD.log" 2>&1 || { tail -30 "$BUILD.log"; exit 1; }
"$PY" -c 'from artiplan_interfaces.action import ExecuteTask; from artiplan_interfaces.msg import ObjectState'
