/* Compiles vtla/core/plugin_abi.h as C99 with -pedantic -Werror: the ABI stays C. */
#include "vtla/core/plugin_abi.h"

static const VtlaParamSpec kParams[] = {{"width", "int", "64", "token width", VTLA_PARAM_HAS_MIN, 1.0, 0.0, 0}};

const VtlaFactory vtla_c_check_factory = {sizeof(VtlaFactory), "encoder", "encoder.c_check", "1.0.0", "C check",
                                          kParams, 1u, 0, 0};
