/* Example firmware: one second of a 1 kHz gyro turning at 90 deg/s about the
 * body z axis (down, NED), integrated with the two-sample coning algorithm;
 * prints the attitude and exits 0 when yaw came out at 90 deg. */
#include <stdio.h>
#include "versor/versor.h"

int main(void)
{
    const float rate_z = 1.5707963f;       /* rad/s */
    const float dt = 1e-3f;                /* s */
    vsr_att att;
    vsr_att_init(&att, vsr_quat_identity(), VSR_ATT_CONING2);
    for (int k = 0; k < 1000; k++)
        vsr_att_add_dtheta(&att, vsr_vec3_make(0.0f, 0.0f, rate_z * dt));
    vsr_quat q_nb = vsr_att_get(&att);
    vsr_euler e = vsr_quat_to_euler(q_nb);
    float err = fabsf(e.yaw - 1.5707963f) + fabsf(e.pitch) + fabsf(e.roll);
    printf("example: q_nb = [%.6f %.6f %.6f %.6f], yaw %.4f deg, error %.2g rad\n",
           (double)q_nb.w, (double)q_nb.x, (double)q_nb.y, (double)q_nb.z,
           (double)(e.yaw * 57.29578f), (double)err);
    int ok = err < 1e-5f;
    printf("example: %s\n", ok ? "ok" : "FAILED");
    return ok ? 0 : 1;
}
