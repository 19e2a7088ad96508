/* Vector rotation u v u^-1: external copies of the inline routines (seed 3.3). */
#include "versor/rotation.h"

extern inline vsr_vec3 vsr_quat_rotate(vsr_quat u, vsr_vec3 v);
extern inline vsr_vec3 vsr_quat_rotate_inv(vsr_quat u, vsr_vec3 v);
