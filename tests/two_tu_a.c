/* Two translation units: this one holds the implementation, two_tu_b.c
   only the declarations; both use the library (a link check). */
#define RBC_IB_IMPLEMENTATION
#include "../rbc_ib.h"
#include <stdio.h>

int use_from_b(void);

int main(void)
{
    rbc_fluid_config c = rbc_fluid_config_init();
    printf("%s %d\n", RBC_IB_VERSION_STRING, c.nx);
    return use_from_b();
}
