#!/usr/bin/env bash
# Installs the Debian packages cbostm needs to build, test and benchmark. Idempotent, and quick
# when everything is already there (no apt-get update unless something is missing).
set -euo pipefail

packages=(
  cmake g++ make pkg-config
  libeigen3-dev libpcl-dev libyaml-cpp-dev libcli11-dev libfmt-dev libsqlite3-dev zlib1g-dev
  libpng-dev libtiff-dev  # depth images (docs/file-formats.md)
  libgtest-dev libgmock-dev libbenchmark-dev
  libcairo2-dev fonts-dejavu-core  # pictures (src/viz): PNG and SVG with text, one drawing path
  liboctomap-dev  # the free-space peer of pipeline_bench (BM_octomap_insert_frame); optional in CMake
  python3 python3-yaml  # the 100-hour run's scripts (tests/map/long_run, docs/patrol.md)
  pybind11-dev python3-pybind11 python3-numpy python3-pytest python3-dev  # the Python bindings (docs/python.md)
  # ROS 1 (Debian's own packaging): rosbag reading and TF (src/bag), the node, rosmaster and `rosbag play`.
  # Without them the library and cboscan build without bag support (docs/building.md).
  librosbag-storage-dev libsensor-msgs-dev libgeometry-msgs-dev libtf2-dev libtf2-msgs-dev
  libtf2-ros-dev ros-core-dev ros-core
  libstd-msgs-dev libdiagnostic-msgs-dev libvisualization-msgs-dev  # what cbostm_node publishes (docs/ros.md)
  libmosquitto-dev mosquitto openssl  # the fleet's MQTT client and the broker its tests start (docs/fleet.md)
)
# --with-peers: libtorch for the PointNet peer (docs/peers.md), and an optimised BLAS, without
# which libtorch falls back to the reference BLAS and trains several times slower.
for arg in "$@"; do
  case "$arg" in
    --with-peers) packages+=(libtorch-dev libopenblas0-serial) ;;
    *) echo "install-deps: unknown option $arg (known: --with-peers)" >&2; exit 2 ;;
  esac
done

missing=()
for p in "${packages[@]}"; do
  dpkg-query -W -f='${Status}' "$p" 2>/dev/null | grep -q "install ok installed" || missing+=("$p")
done
if ((${#missing[@]} == 0)); then
  exit 0
fi

sudo=""
if [ "$(id -u)" -ne 0 ]; then sudo="sudo"; fi
echo "install-deps: installing ${missing[*]}" >&2
$sudo apt-get update -qq
DEBIAN_FRONTEND=noninteractive $sudo apt-get install -y -qq --no-install-recommends "${missing[@]}" >/dev/null
