/* Placeholder until its implementation lands (see the issue tracker). */
#ifndef VERSOR_CYCLES_H
#define VERSOR_CYCLES_H
#include "types.h"
#endif
