/* Placeholder until its implementation lands (see the issue tracker). */
#ifndef VERSOR_CAN_IMU_H
#define VERSOR_CAN_IMU_H
#include "types.h"
#endif
