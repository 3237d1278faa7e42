/* libFuzzer harness: the checkpoint loader (make fuzz). The first byte
   picks the mode, so that an input means the same thing in any order (a
   corpus file replays alone): mode % 4 == 3 writes the rest as the file
   (header parsing); any other mode takes the rest as a payload and wraps it
   in a valid header and CRC, so that the fuzzer reaches the payload parser
   and not only the CRC check. Grids larger than 64 x 64 are skipped to keep
   each run fast; a state that loads is stepped once. */
#define RBC_IB_IMPLEMENTATION
#include "../rbc_ib.h"
#include <stdint.h>
#include <unistd.h>

int LLVMFuzzerTestOneInput(const uint8_t *data, size_t size);

int LLVMFuzzerTestOneInput(const uint8_t *data, size_t size)
{
    char path[64], msg[512];
    rbc_sim *s = NULL;
    FILE *fp;
    int raw, i;
    if (size < 1) return 0;
    raw = data[0] % 4 == 3;
    ++data, --size;
    snprintf(path, sizeof path, "/tmp/rbc_fuzz_%d.ckp", (int)getpid());
    if (!raw && size >= 32) {
        unsigned long long nx = 0, ny = 0;
        for (i = 0; i < 8; ++i) nx |= (unsigned long long)data[16 + i] << (8 * i), ny |= (unsigned long long)data[24 + i] << (8 * i);
        if (nx > 64 || ny > 64) return 0;
    }
    fp = fopen(path, "wb");
    if (!fp) return 0;
    if (raw) {
        fwrite(data, 1, size, fp);
    } else {
        unsigned char head[24], tail[4];
        const unsigned long crc = (unsigned long)crc32(crc32(0L, Z_NULL, 0), data, (uInt)size);
        memcpy(head, "RBCIBCKP", 8);
        for (i = 0; i < 4; ++i) head[8 + i] = (unsigned char)(1u >> (8 * i));
        for (i = 0; i < 4; ++i) head[12 + i] = (unsigned char)(0x01020304u >> (8 * i));
        for (i = 0; i < 8; ++i) head[16 + i] = (unsigned char)((unsigned long long)size >> (8 * i));
        for (i = 0; i < 4; ++i) tail[i] = (unsigned char)(crc >> (8 * i));
        fwrite(head, 1, sizeof head, fp);
        fwrite(data, 1, size, fp);
        fwrite(tail, 1, 4, fp);
    }
    fclose(fp);
    if (rbc_sim_load(path, NULL, &s, msg, sizeof msg) == RBC_SUCCESS) {
        /* a loaded state must also step without crashing (bounded work) */
        if (rbc_fluid_config_get(rbc_sim_fluid(s)).max_substeps <= 1000) rbc_sim_step(s);
        rbc_sim_destroy(s);
    }
    return 0;
}
