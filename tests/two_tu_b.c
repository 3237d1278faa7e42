#include "../rbc_ib.h"
#include <string.h>

int use_from_b(void)
{
    rbc_membrane m = rbc_membrane_init(76, 2.8e-6, 3e-10, 0.55);
    return strstr(rbc_result_string(RBC_ERROR_IO), "RBC_ERROR_IO") != NULL && m.nodes == 76 ? 0 : 1;
}
