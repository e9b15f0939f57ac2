#!/usr/bin/env bash
# lcm-spy with uvd's message types (uvd.* and bot_core.image_t) and the Java 17 workaround.
# Usage: deploy/lcm-spy.sh [--lcm-url=URL] [other lcm-spy options]
# The jar comes from the build (build/share/java/uvd_lcm_types.jar); UVD_LCM_JAR overrides it.
set -euo pipefail
root=$(cd "$(dirname "$0")/.." && pwd)
jar=${UVD_LCM_JAR:-$root/build/share/java/uvd_lcm_types.jar}
if [[ ! -f $jar ]]; then
  echo "lcm-spy.sh: $jar not found; build first (deploy/build.sh)" >&2
  exit 1
fi
# lcm-spy finds message types by scanning the class path for LCM classes.
export CLASSPATH="$jar:/usr/share/java/lcm.jar:/usr/share/java/jchart2d.jar${CLASSPATH:+:$CLASSPATH}"
# Java 17 refuses the -Xincgc that lcm-spy's launcher passes unless told to ignore it.
export JDK_JAVA_OPTIONS="-XX:+IgnoreUnrecognizedVMOptions${JDK_JAVA_OPTIONS:+ $JDK_JAVA_OPTIONS}"
exec java -server -Djava.net.preferIPv4Stack=true -Xincgc -Xmx256m -Xms64m -ea \
  -cp "$CLASSPATH" lcm.spy.Spy "$@"
