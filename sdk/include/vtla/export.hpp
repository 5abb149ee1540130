#pragma once
// Symbol export for libvtla (the facade). Built with -fvisibility=hidden; VTLA_API marks the API.
#define VTLA_API __attribute__((visibility("default")))
