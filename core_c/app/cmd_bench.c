/* cmd_bench.c -- placeholder until `tdv bench` is built. */
#include "app.h"

int tdv_cmd_bench(int argc, char **argv) {
  (void)argc;
  (void)argv;
  return tdv_app_usage("bench", "not available in this build");
}
