/* Exact guest instruction counts for the firmware under QEMU (TCG plugin, API version 1, as in
 * QEMU 7.2): an inline add per executed instruction, and a line on stderr each time the
 * instruction at addr=<hex> (the firmware's `bench_marker`) executes:
 *   icount: marker N at COUNT insns (delta D)
 * Debian ships no qemu-plugin.h, so the few declarations used are written out here, as QEMU
 * 7.2's include/qemu/qemu-plugin.h declares them.
 * Build: gcc -O2 -shared -fPIC -o libicount.so icount.c (scripts/measure-firmware does). */
#include <stdbool.h>
#include <stdint.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#define EXPORT __attribute__((visibility("default")))
typedef uint64_t qemu_plugin_id_t;
typedef struct {
    const char *target_name;
    struct { int min, cur; } version;
    bool system_emulation;
    union { struct { int smp_vcpus, max_vcpus; } system; };
} qemu_info_t;
struct qemu_plugin_tb;
struct qemu_plugin_insn;
enum qemu_plugin_cb_flags { QEMU_PLUGIN_CB_NO_REGS, QEMU_PLUGIN_CB_R_REGS, QEMU_PLUGIN_CB_RW_REGS };
enum qemu_plugin_op { QEMU_PLUGIN_INLINE_ADD_U64 };
void qemu_plugin_register_vcpu_tb_trans_cb(qemu_plugin_id_t,
                                           void (*)(qemu_plugin_id_t, struct qemu_plugin_tb *));
size_t qemu_plugin_tb_n_insns(const struct qemu_plugin_tb *);
struct qemu_plugin_insn *qemu_plugin_tb_get_insn(const struct qemu_plugin_tb *, size_t);
uint64_t qemu_plugin_insn_vaddr(const struct qemu_plugin_insn *);
void qemu_plugin_register_vcpu_insn_exec_inline(struct qemu_plugin_insn *, enum qemu_plugin_op,
                                                void *, uint64_t);
void qemu_plugin_register_vcpu_insn_exec_cb(struct qemu_plugin_insn *,
                                            void (*)(unsigned int, void *),
                                            enum qemu_plugin_cb_flags, void *);
void qemu_plugin_register_atexit_cb(qemu_plugin_id_t, void (*)(qemu_plugin_id_t, void *), void *);
void qemu_plugin_outs(const char *);

EXPORT int qemu_plugin_version = 1;

static uint64_t count, last, marker = UINT64_MAX;
static int hits;

static void on_marker(unsigned int vcpu, void *u) {
    char b[128];
    (void)vcpu; (void)u;
    snprintf(b, sizeof b, "icount: marker %d at %llu insns (delta %llu)\n", hits++,
             (unsigned long long)count, (unsigned long long)(count - last));
    qemu_plugin_outs(b);
    last = count;
}

static void on_tb(qemu_plugin_id_t id, struct qemu_plugin_tb *tb) {
    (void)id;
    for (size_t i = 0, n = qemu_plugin_tb_n_insns(tb); i < n; i++) {
        struct qemu_plugin_insn *in = qemu_plugin_tb_get_insn(tb, i);
        if ((qemu_plugin_insn_vaddr(in) & ~1ull) == marker)
            qemu_plugin_register_vcpu_insn_exec_cb(in, on_marker, QEMU_PLUGIN_CB_NO_REGS, NULL);
        qemu_plugin_register_vcpu_insn_exec_inline(in, QEMU_PLUGIN_INLINE_ADD_U64, &count, 1);
    }
}

static void on_atexit(qemu_plugin_id_t id, void *u) {
    char b[64];
    (void)id; (void)u;
    snprintf(b, sizeof b, "icount: total %llu insns\n", (unsigned long long)count);
    qemu_plugin_outs(b);
}

EXPORT int qemu_plugin_install(qemu_plugin_id_t id, const qemu_info_t *info, int argc,
                               char **argv) {
    (void)info;
    for (int i = 0; i < argc; i++)
        if (!strncmp(argv[i], "addr=", 5)) marker = strtoull(argv[i] + 5, NULL, 16) & ~1ull;
    qemu_plugin_register_vcpu_tb_trans_cb(id, on_tb);
    qemu_plugin_register_atexit_cb(id, on_atexit, NULL);
    return 0;
}
