#include "msyn.h"

#define MSYN_STR_(x) #x
#define MSYN_STR(x) MSYN_STR_(x)

const char *msyn_version(void)
{
    return MSYN_STR(MSYN_VERSION_MAJOR) "." MSYN_STR(MSYN_VERSION_MINOR) "." MSYN_STR(
        MSYN_VERSION_PATCH);
}
