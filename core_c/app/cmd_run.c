/* cmd_run.c -- placeholder until `tdv run` is built. */
#include "app.h"

int tdv_cmd_run(int argc, char **argv) {
  (void)argc;
  (void)argv;
  return tdv_app_usage("run", "not available in this build");
}
