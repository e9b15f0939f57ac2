#!/usr/bin/env bash
# An installed uvd, used by a project outside the tree: `cmake --install` into a fresh prefix;
# the consumer project (tests/e2e/consumer, copied out of the tree) built against the prefix
# with find_package(uvd) (the client in a shared library) and a second build of it with
# pkg-config; neither may see an include path into uvd's source or build tree, and the consumer
# includes the public names only (<uvd/client.h>). Both then record a demo and follow it
# through the installed uvdd.
# Run through netns_run.sh (ttl=0, loopback only).
# Usage: install_consumer_test.sh BUILD_DIR SOURCE_DIR
set -euo pipefail
build=$(realpath "$1")
source=$(realpath "$2")
source "$(dirname "$0")/bus_test_lib.sh" install_consumer_test.sh /tmp/uvd_consumer.XXXXXX
prefix=$dir/prefix
url="udpm://239.255.76.67:7667?ttl=0&recv_buf_size=4194304"

cmake --install "$build" --prefix "$prefix" >"$dir/install.log"
for f in bin/uvdd bin/uvd bin/uvd-sim bin/uvd-policy include/uvd/uvd/client.h \
         include/uvd/uvd/bus.h include/uvd/uvd/proto/channels.h include/uvd/uvd/frame_t.hpp \
         include/uvd/bot_core/image_t.hpp lib/cmake/uvd/uvdConfig.cmake \
         lib/pkgconfig/uvd-client.pc lib/uvd/libuvd_torchscript.so; do
  [[ -e "$prefix/$f" ]] || { echo "install: $prefix/$f missing"; exit 1; }
done
# The public API is uvd/ (and the bot_core message types) under include/uvd, nothing that
# spells the source layout (clients/, daemon/, proto_lcm/).
extra=$(ls "$prefix/include/uvd" | grep -vx -e uvd -e bot_core || true)
[[ -z "$extra" ]] || { echo "install: include/uvd holds more than uvd/ and bot_core/:" $extra; exit 1; }
# Every public header compiles on its own with only the prefix (and OpenCV, LCM): each reaches
# only headers under the prefix, by their public names.
for header in $(cd "$prefix/include/uvd" && find uvd bot_core -name '*.h' -o -name '*.hpp' | sort); do
  echo "#include <$header>" | g++ -std=c++17 -fsyntax-only -x c++ - \
    -I"$prefix/include/uvd" $(pkg-config --cflags opencv4 lcm) ||
    { echo "install: <$header> does not compile against the prefix alone"; exit 1; }
done

cp -r "$source/tests/e2e/consumer" "$dir/consumer"
cmake -S "$dir/consumer" -B "$dir/consumer/build" -DCMAKE_PREFIX_PATH="$prefix" \
      -DCMAKE_EXPORT_COMPILE_COMMANDS=ON >"$dir/configure.log"
cmake --build "$dir/consumer/build" -j2 >"$dir/build.log" ||
  { cat "$dir/build.log"; exit 1; }
if grep -E -- "-I(system )?($source|$build)" "$dir/consumer/build/compile_commands.json"; then
  echo "the consumer was compiled with an include path into uvd's tree"; exit 1
fi
readelf -d "$dir/consumer/build/librobot_plugin.so" | grep -q "NEEDED.*liblcm" ||
  { echo "librobot_plugin.so does not link LCM: the client did not go into it"; exit 1; }

# The same consumer with pkg-config only.
export PKG_CONFIG_PATH="$prefix/lib/pkgconfig"
g++ -std=c++17 -fPIC -shared -o "$dir/libplugin_pc.so" "$dir/consumer/robot_plugin.cpp" \
  $(pkg-config --cflags uvd-client) $(pkg-config --libs uvd-client)
g++ -std=c++17 -o "$dir/consumer_pc" "$dir/consumer/main.cpp" -L"$dir" -lplugin_pc \
  -Wl,-rpath,"$dir"

"$prefix/bin/uvdd" --lcm-url "$url" --data-dir "$dir/data" >"$dir/uvdd.log" 2>&1 &
pids+=($!)
"$dir/consumer/build/consumer" "$url" task-cmake | tee "$dir/cmake_run.log"
"$dir/consumer_pc" "$url" task-pkgconfig | tee "$dir/pc_run.log"
[[ -f "$dir/data/tasks/task-cmake.task" && -f "$dir/data/tasks/task-pkgconfig.task" ]] ||
  { echo "uvdd did not store both tasks"; ls -R "$dir/data"; cat "$dir/uvdd.log"; exit 1; }
# The Python package from the prefix alone (not the build tree), beside nothing named uvd or
# bot_core, reads the task the consumer stored through the installed uvdd.
python_site=$(echo "$prefix"/lib/python3.*/dist-packages)
for top in uvd bot_core; do
  [[ ! -e "$python_site/$top" ]] || { echo "install: $python_site/$top would shadow another $top"; exit 1; }
done
PYTHONPATH=$python_site /usr/bin/python3 - "$prefix" "$dir/data" <<'PY'
import sys
import numpy as np
import uvdpy
assert uvdpy.__file__.startswith(sys.argv[1]), f"uvdpy imported from {uvdpy.__file__}"
task = uvdpy.read_task("task-cmake", sys.argv[2])
assert list(task.subgoals) == uvdpy.decompose(task.embeddings).subgoals.tolist()
print(f"installed uvdpy ({uvdpy.__file__}): task-cmake's {len(task.embeddings)} stored "
      f"embeddings decompose to its stored subgoals {task.subgoals.tolist()}")
PY
echo "install_consumer_test: ok"
