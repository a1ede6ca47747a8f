/* cmd_ltc.c -- placeholder until `tdv ltc` is built. */
#include "app.h"

int tdv_cmd_ltc(int argc, char **argv) {
  (void)argc;
  (void)argv;
  return tdv_app_usage("ltc", "not available in this build");
}
