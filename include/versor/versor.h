/* versor — C99 single-precision attitude library. One include for all of it.
 * Conventions: see types.h (Hamilton, scalar first, q_nb maps body to NED). */
#ifndef VERSOR_H
#define VERSOR_H

#include "types.h"
#include "quat.h"
#include "vec3.h"
#include "rotation.h"
#include "interp.h"
#include "att.h"
#include "cycles.h"
#include "can_imu.h"
#include "node.h"

#endif
