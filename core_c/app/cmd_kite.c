/* cmd_kite.c -- placeholder until `tdv kite` is built. */
#include "app.h"

int tdv_cmd_kite(int argc, char **argv) {
  (void)argc;
  (void)argv;
  return tdv_app_usage("kite", "not available in this build");
}
