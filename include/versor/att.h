/* Placeholder until its implementation lands (see the issue tracker). */
#ifndef VERSOR_ATT_H
#define VERSOR_ATT_H
#include "types.h"
#endif
