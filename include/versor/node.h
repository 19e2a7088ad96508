/* Placeholder until its implementation lands (see the issue tracker). */
#ifndef VERSOR_NODE_H
#define VERSOR_NODE_H
#include "types.h"
#endif
