# Source me (bash): venv + workspace overlay + middleware confined to loopback.
_pf_root="$(cd "$(dirname "${BASH_SOURCE[0]}")" && pwd)"
if [ ! -f "$_pf_root/ros2_ws/install/setup.bash" ]; then
  echo "env.sh: workspace not built; run 'make setup' first" >&2
  return 1 2>/dev/null || exit 1
fi
source "$_pf_root/.venv/bin/activate"
# colcon does not chain the venv: the ROS wheels' ament index lives in the venv prefix.
export AMENT_PREFIX_PATH="$VIRTUAL_ENV${AMENT_PREFIX_PATH:+:$AMENT_PREFIX_PATH}"
source "$_pf_root/ros2_ws/install/setup.bash"
export RMW_IMPLEMENTATION=rmw_fastrtps_cpp
export ROS_AUTOMATIC_DISCOVERY_RANGE=LOCALHOST   # no discovery traffic leaves the machine
export FASTDDS_BUILTIN_TRANSPORTS=UDPv4          # no /dev/shm segments left after a kill
export ROS_LOG_DIR="$_pf_root/ros2_ws/log/ros"
export MPLBACKEND=Agg
# ros2cli is not on PyPI: provide `ros2 run` only when no real ros2 is installed.
if ! command -v ros2 >/dev/null 2>&1; then export PATH="$_pf_root/tools/bin:$PATH"; fi
export PARAFOIL_ROOT="$_pf_root"
unset _pf_root
