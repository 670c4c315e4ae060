// SPDX-License-Identifier: GPL-2.0-or-later
// insncount.c: a QEMU TCG plugin (API version 1, QEMU 7.2) that counts guest instructions between marker
// addresses: every executed instruction adds 1 to a counter (inline op, no callback), and executing the first
// instruction at `begin` or at `end` snapshots it. Each begin..end pair is one window, printed as
// "chatrl-insncount window <i> <insns>" (instructions from begin's first up to, not including, end's first).
// Debian's qemu-system-arm exports the plugin API but ships no qemu-plugin.h, so the few declarations used are
// copied from QEMU's include/qemu/qemu-plugin.h (GPL-2.0-or-later, hence this file's licence; it is a host tool
// and is never linked into chatrl). Build: cc -O2 -shared -fPIC -fvisibility=hidden -o libinsncount.so insncount.c
// Run: qemu-system-arm ... -plugin ./libinsncount.so,begin=0x<addr>,end=0x<addr> -d plugin -D insns.log
// Profile mode (profile=on, no markers): every instruction also adds 1 to its own address's counter, and the exit
// prints "chatrl-insncount insn 0x<addr> <count>" for each address executed, in address order (bench/mcu/
// insn-profile.sh sums them per function).
#include <inttypes.h>
#include <stddef.h>
#include <stdint.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

// --- from qemu/qemu-plugin.h (QEMU 7.2, QEMU_PLUGIN_VERSION 1) ---
typedef uint64_t qemu_plugin_id_t;
struct qemu_plugin_tb;
struct qemu_plugin_insn;
enum qemu_plugin_cb_flags { QEMU_PLUGIN_CB_NO_REGS, QEMU_PLUGIN_CB_R_REGS, QEMU_PLUGIN_CB_RW_REGS };
enum qemu_plugin_op { QEMU_PLUGIN_INLINE_ADD_U64 };
typedef void (*qemu_plugin_vcpu_tb_trans_cb_t)(qemu_plugin_id_t id, struct qemu_plugin_tb* tb);
typedef void (*qemu_plugin_vcpu_udata_cb_t)(unsigned int vcpu_index, void* userdata);
typedef void (*qemu_plugin_udata_cb_t)(qemu_plugin_id_t id, void* userdata);
void qemu_plugin_register_vcpu_tb_trans_cb(qemu_plugin_id_t id, qemu_plugin_vcpu_tb_trans_cb_t cb);
size_t qemu_plugin_tb_n_insns(const struct qemu_plugin_tb* tb);
struct qemu_plugin_insn* qemu_plugin_tb_get_insn(const struct qemu_plugin_tb* tb, size_t idx);
uint64_t qemu_plugin_insn_vaddr(const struct qemu_plugin_insn* insn);
void qemu_plugin_register_vcpu_insn_exec_inline(struct qemu_plugin_insn* insn, enum qemu_plugin_op op, void* ptr,
                                                uint64_t imm);
void qemu_plugin_register_vcpu_insn_exec_cb(struct qemu_plugin_insn* insn, qemu_plugin_vcpu_udata_cb_t cb,
                                            enum qemu_plugin_cb_flags flags, void* userdata);
void qemu_plugin_register_atexit_cb(qemu_plugin_id_t id, qemu_plugin_udata_cb_t cb, void* userdata);
void qemu_plugin_outs(const char* string);
// --- end of copied declarations ---

#define EXPORT __attribute__((visibility("default")))

EXPORT int qemu_plugin_version = 1;

static uint64_t insn_count;       // instructions executed so far (single vCPU: the mps2 boards have one)
static uint64_t begin_addr = UINT64_MAX;
static uint64_t end_addr = UINT64_MAX;
static uint64_t window_start;
static int window_open;
static unsigned long windows;
static unsigned long unmatched_ends;

// Profile mode: one counter per translated instruction, in chunks that never move (the inline adds point into
// them); a re-translated address gets a second counter, summed at exit.
struct insn_slot {
  uint64_t vaddr;
  uint64_t count;
};
enum { SLOTS_PER_CHUNK = 4096 };
struct slot_chunk {
  struct insn_slot slot[SLOTS_PER_CHUNK];
  struct slot_chunk* next;
};
static int profile;
static struct slot_chunk* chunks;  // the newest first
static size_t used_in_newest = SLOTS_PER_CHUNK;
static size_t slots_total;

static struct insn_slot* new_slot(uint64_t vaddr) {
  if (used_in_newest == SLOTS_PER_CHUNK) {
    struct slot_chunk* c = calloc(1, sizeof *c);
    if (c == NULL) return NULL;
    c->next = chunks;
    chunks = c;
    used_in_newest = 0;
  }
  struct insn_slot* s = &chunks->slot[used_in_newest++];
  s->vaddr = vaddr;
  ++slots_total;
  return s;
}

static int by_vaddr(const void* a, const void* b) {
  const uint64_t x = ((const struct insn_slot*)a)->vaddr, y = ((const struct insn_slot*)b)->vaddr;
  return x < y ? -1 : (x > y ? 1 : 0);
}

static void print_profile(void) {
  struct insn_slot* all = malloc((slots_total ? slots_total : 1) * sizeof *all);
  if (all == NULL) {
    qemu_plugin_outs("chatrl-insncount error: no memory for the profile\n");
    return;
  }
  size_t n = 0;
  for (struct slot_chunk* c = chunks; c != NULL; c = c->next) {
    const size_t used = c == chunks ? used_in_newest : SLOTS_PER_CHUNK;
    for (size_t i = 0; i < used; ++i) all[n++] = c->slot[i];
  }
  qsort(all, n, sizeof *all, by_vaddr);
  char line[96];
  for (size_t i = 0; i < n;) {
    uint64_t count = 0;
    size_t j = i;
    for (; j < n && all[j].vaddr == all[i].vaddr; ++j) count += all[j].count;
    if (count != 0) {
      snprintf(line, sizeof line, "chatrl-insncount insn 0x%" PRIx64 " %" PRIu64 "\n", all[i].vaddr, count);
      qemu_plugin_outs(line);
    }
    i = j;
  }
  free(all);
}

static void on_begin(unsigned int vcpu_index, void* userdata) {
  (void)vcpu_index;
  (void)userdata;
  window_start = insn_count;
  window_open = 1;
}

static void on_end(unsigned int vcpu_index, void* userdata) {
  (void)vcpu_index;
  (void)userdata;
  if (!window_open) {
    ++unmatched_ends;
    return;
  }
  char line[96];
  snprintf(line, sizeof line, "chatrl-insncount window %lu %" PRIu64 "\n", windows, insn_count - window_start);
  qemu_plugin_outs(line);
  ++windows;
  window_open = 0;
}

static void on_tb_translate(qemu_plugin_id_t id, struct qemu_plugin_tb* tb) {
  (void)id;
  const size_t n = qemu_plugin_tb_n_insns(tb);
  for (size_t i = 0; i < n; ++i) {
    struct qemu_plugin_insn* insn = qemu_plugin_tb_get_insn(tb, i);
    const uint64_t vaddr = qemu_plugin_insn_vaddr(insn);
    // The snapshot callbacks go before the inline add on their instruction, so both ends see the same order.
    if (vaddr == begin_addr) qemu_plugin_register_vcpu_insn_exec_cb(insn, on_begin, QEMU_PLUGIN_CB_NO_REGS, NULL);
    if (vaddr == end_addr) qemu_plugin_register_vcpu_insn_exec_cb(insn, on_end, QEMU_PLUGIN_CB_NO_REGS, NULL);
    qemu_plugin_register_vcpu_insn_exec_inline(insn, QEMU_PLUGIN_INLINE_ADD_U64, &insn_count, 1);
    if (profile) {
      struct insn_slot* slot = new_slot(vaddr);
      if (slot != NULL) qemu_plugin_register_vcpu_insn_exec_inline(insn, QEMU_PLUGIN_INLINE_ADD_U64, &slot->count, 1);
    }
  }
}

static void on_plugin_exit(qemu_plugin_id_t id, void* userdata) {
  (void)id;
  (void)userdata;
  char line[128];
  snprintf(line, sizeof line, "chatrl-insncount total %" PRIu64 " windows %lu unmatched-ends %lu%s\n", insn_count,
           windows, unmatched_ends, window_open ? " (last window still open)" : "");
  qemu_plugin_outs(line);
  if (profile) print_profile();
}

static int parse_address(const char* text, uint64_t* out) {
  char* end = NULL;
  const unsigned long long value = strtoull(text, &end, 0);
  if (end == text || *end != '\0') return 0;
  *out = (uint64_t)value & ~(uint64_t)1;  // a Thumb symbol's address has bit 0 set; instructions do not
  return 1;
}

EXPORT int qemu_plugin_install(qemu_plugin_id_t id, const void* info, int argc, char** argv) {
  (void)info;
  for (int i = 0; i < argc; ++i) {
    const char* arg = argv[i];
    int ok = 0;
    if (strncmp(arg, "begin=", 6) == 0) ok = parse_address(arg + 6, &begin_addr);
    if (strncmp(arg, "end=", 4) == 0) ok = parse_address(arg + 4, &end_addr);
    if (strcmp(arg, "profile=on") == 0) ok = profile = 1;
    if (!ok) {
      fprintf(stderr, "insncount: error: bad argument '%s' (expected begin=0x<addr> and end=0x<addr>, or profile=on)\n",
              arg);
      return -1;
    }
  }
  if (!profile && (begin_addr == UINT64_MAX || end_addr == UINT64_MAX || begin_addr == end_addr)) {
    fprintf(stderr, "insncount: error: need two different addresses begin=0x<addr>,end=0x<addr> (or profile=on)\n");
    return -1;
  }
  qemu_plugin_register_vcpu_tb_trans_cb(id, on_tb_translate);
  qemu_plugin_register_atexit_cb(id, on_plugin_exit, NULL);
  return 0;
}
