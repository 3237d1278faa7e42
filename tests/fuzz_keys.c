/* libFuzzer harness: rbc_run's config-file parser and key checks on
   arbitrary text (make fuzz). */
#include "../tools/rbc_run_keys.h"
#include <stdint.h>

int LLVMFuzzerTestOneInput(const uint8_t *data, size_t size);

int LLVMFuzzerTestOneInput(const uint8_t *data, size_t size)
{
    static kv list[512];
    params p;
    int n = 0, i;
    const char *c = "shear";
    if (parse_config_text((const char *)data, size, "fuzz", list, &n, 512) != 0) return 0;
    for (i = 0; i < n; ++i)
        if (!strcmp(list[i].key, "case")) c = list[i].val;
    if (strcmp(c, "relax") && strcmp(c, "rest") && strcmp(c, "shear") && strcmp(c, "poiseuille") && strcmp(c, "migrate"))
        return 0;
    defaults(&p, c);
    for (i = 0; i < n; ++i)
        if (set_key(&p, &list[i])) break;
    (void)help;
    return 0;
}
