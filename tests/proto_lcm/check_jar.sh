#!/usr/bin/env bash
# Checks that the lcm-spy jar has a class for every .lcm file and that Java's fingerprint of
# bot_core.image_t equals the published one. Usage: check_jar.sh JAR LCM_JAR PROTO_DIR
set -euo pipefail
jar=$1 lcm_jar=$2 proto=$3
listing=$(jar tf "$jar")
for f in "$proto"/*/*.lcm; do
  pkg=$(basename "$(dirname "$f")") type=$(basename "$f" .lcm)
  grep -qx "$pkg/$type.class" <<<"$listing" || { echo "missing $pkg/$type.class in $jar"; exit 1; }
done
work=$(mktemp -d)
trap 'rm -rf "$work"' EXIT
cat >"$work/Fingerprint.java" <<'JAVA'
public class Fingerprint {
  public static void main(String[] args) {
    System.out.println(Long.toUnsignedString(bot_core.image_t.LCM_FINGERPRINT, 16));
  }
}
JAVA
javac -nowarn -cp "$jar:$lcm_jar" -d "$work" "$work/Fingerprint.java"
got=$(java -cp "$work:$jar:$lcm_jar" Fingerprint)
# rotl1(0x6fee6cb20472ff6a + rotl1(0x4d25b1a682bbfdc7)): the published bases, as derived and
# checked against the C++ types in lcm_types_test.
expected=14739ffe13d5f5f0
echo "java bot_core.image_t fingerprint: $got (expected $expected)"
[[ "$got" == "$expected" ]]
