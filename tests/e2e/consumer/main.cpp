// consumer URL TASK: the consumer's program, linking only its own plugin.
#include <cstdio>

#include "robot_plugin.h"

int main(int argc, char** argv) {
  if (argc != 3) {
    std::fprintf(stderr, "usage: consumer LCM_URL TASK\n");
    return 2;
  }
  return record_and_follow(argv[1], argv[2]);
}
