/* cmd_check.c -- placeholder until `tdv check` is built. */
#include "app.h"

int tdv_cmd_check(int argc, char **argv) {
  (void)argc;
  (void)argv;
  return tdv_app_usage("check", "not available in this build");
}
