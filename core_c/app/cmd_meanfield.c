/* cmd_meanfield.c -- placeholder until `tdv meanfield` is built. */
#include "app.h"

int tdv_cmd_meanfield(int argc, char **argv) {
  (void)argc;
  (void)argv;
  return tdv_app_usage("meanfield", "not available in this build");
}
