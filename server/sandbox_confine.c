/*
** sandbox_confine: seccomp and Landlock for the HDF5 upload reader (see
** sandbox_confine.h for what is refused and why).
**
** The filter is a deny list, not an allow list: the child runs glibc,
** HDF5 and, in the test build, the sanitizer runtime, whose exact system
** calls no one here controls, and a call they need that an allow list
** forgot would turn into refused uploads.  What it denies is what a
** subverted reader could use to reach beyond its own memory: the network,
** other processes, programs, and files other than its upload.  Denied
** calls fail with EPERM (the library sees an error, not a kill).
*/
#include "sandbox_confine.h"

#include <errno.h>
#include <fcntl.h>
#include <linux/audit.h>
#include <linux/filter.h>
#include <linux/landlock.h>
#include <linux/seccomp.h>
#include <stddef.h>
#include <string.h>
#include <sys/prctl.h>
#include <sys/syscall.h>
#include <unistd.h>

#if defined(__SANITIZE_ADDRESS__)
#define CONFINE_ASAN 1
#elif defined(__has_feature)
#if __has_feature(address_sanitizer)
#define CONFINE_ASAN 1
#endif
#endif

#if defined(__x86_64__)
#define CONFINE_ARCH AUDIT_ARCH_X86_64
#elif defined(__aarch64__)
#define CONFINE_ARCH AUDIT_ARCH_AARCH64
#endif

/* ---- Landlock ------------------------------------------------------- */

int sandbox_confine_landlock_abi(void) {
#ifdef SYS_landlock_create_ruleset
  long abi = syscall(SYS_landlock_create_ruleset, NULL, 0, LANDLOCK_CREATE_RULESET_VERSION);
  return abi > 0 ? (int)abi : 0;
#else
  return 0;
#endif
}

/* Every file-system right the kernel's ABI knows (and these headers). */
static __u64 fs_rights(int abi) {
  __u64 r = LANDLOCK_ACCESS_FS_EXECUTE | LANDLOCK_ACCESS_FS_WRITE_FILE |
            LANDLOCK_ACCESS_FS_READ_FILE | LANDLOCK_ACCESS_FS_READ_DIR |
            LANDLOCK_ACCESS_FS_REMOVE_DIR | LANDLOCK_ACCESS_FS_REMOVE_FILE |
            LANDLOCK_ACCESS_FS_MAKE_CHAR | LANDLOCK_ACCESS_FS_MAKE_DIR |
            LANDLOCK_ACCESS_FS_MAKE_REG | LANDLOCK_ACCESS_FS_MAKE_SOCK |
            LANDLOCK_ACCESS_FS_MAKE_FIFO | LANDLOCK_ACCESS_FS_MAKE_BLOCK |
            LANDLOCK_ACCESS_FS_MAKE_SYM;
#ifdef LANDLOCK_ACCESS_FS_REFER
  if (abi >= 2) r |= LANDLOCK_ACCESS_FS_REFER;
#endif
#ifdef LANDLOCK_ACCESS_FS_TRUNCATE
  if (abi >= 3) r |= LANDLOCK_ACCESS_FS_TRUNCATE;
#endif
  (void)abi;
  return r;
}

static int allow_beneath(int ruleset, const char *path, __u64 rights) {
  int fd = open(path, O_PATH | O_CLOEXEC);
  if (fd < 0) return -1;
  struct landlock_path_beneath_attr pb = {.allowed_access = rights, .parent_fd = fd};
  long rc = syscall(SYS_landlock_add_rule, ruleset, LANDLOCK_RULE_PATH_BENEATH, &pb, 0);
  close(fd);
  return rc < 0 ? -1 : 0;
}

/* The ABI applied, 0 without Landlock, -1 with err when it failed. */
static int apply_landlock(const char *readable, cr_error *err) {
  int abi = sandbox_confine_landlock_abi();
  if (abi < 1) return 0;
  struct landlock_ruleset_attr ra = {.handled_access_fs = fs_rights(abi)};
  int rs = (int)syscall(SYS_landlock_create_ruleset, &ra, sizeof ra, 0);
  if (rs < 0)
    return cr_error_set(err, CR_EIO, NULL, "landlock ruleset: %s", strerror(errno)), -1;
#ifndef CONFINE_ASAN
  int rc = allow_beneath(rs, readable, LANDLOCK_ACCESS_FS_READ_FILE);
#else
  /* The sanitizer runtime reads /proc (LeakSanitizer's thread list, the
  ** maps) and the binaries it symbolizes (the leak suppressions match
  ** function names): everything is readable, nothing else is allowed. */
  (void)readable;
  int rc = allow_beneath(rs, "/", LANDLOCK_ACCESS_FS_READ_FILE | LANDLOCK_ACCESS_FS_READ_DIR);
#endif
  if (rc == 0) rc = (int)syscall(SYS_landlock_restrict_self, rs, 0);
  int e = errno;
  close(rs);
  if (rc < 0) return cr_error_set(err, CR_EIO, NULL, "landlock: %s", strerror(e)), -1;
  return abi;
}

/* ---- seccomp -------------------------------------------------------- */

#define FILTER_MAX 512
#define DENY (SECCOMP_RET_ERRNO | (EPERM & SECCOMP_RET_DATA))
#define ARG_LO(k) ((__u32)offsetof(struct seccomp_data, args[k])) /* little-endian */

typedef struct filter {
  struct sock_filter ins[FILTER_MAX];
  unsigned short n;
  int full;
} filter;

static void put(filter *f, struct sock_filter in) {
  if (f->n < FILTER_MAX) f->ins[f->n++] = in;
  else f->full = 1;
}

static void load_nr(filter *f) {
  put(f, (struct sock_filter)BPF_STMT(BPF_LD | BPF_W | BPF_ABS, offsetof(struct seccomp_data, nr)));
}

/* nr refused outright (A holds the call's number). */
static void deny_nr(filter *f, long nr) {
  put(f, (struct sock_filter)BPF_JUMP(BPF_JMP | BPF_JEQ | BPF_K, (__u32)nr, 0, 1));
  put(f, (struct sock_filter)BPF_STMT(BPF_RET | BPF_K, DENY));
}

/* nr allowed only when (arg k & mask) == 0: an open without write flags. */
static void deny_nr_if_bits(filter *f, long nr, int k, __u32 mask) {
  load_nr(f);
  put(f, (struct sock_filter)BPF_JUMP(BPF_JMP | BPF_JEQ | BPF_K, (__u32)nr, 0, 3));
  put(f, (struct sock_filter)BPF_STMT(BPF_LD | BPF_W | BPF_ABS, ARG_LO(k)));
  put(f, (struct sock_filter)BPF_JUMP(BPF_JMP | BPF_JSET | BPF_K, mask, 0, 1));
  put(f, (struct sock_filter)BPF_STMT(BPF_RET | BPF_K, DENY));
}

/* nr allowed only when arg k is a or b (b == a: one value). */
static void deny_nr_unless_arg(filter *f, long nr, int k, __u32 a, __u32 b) {
  load_nr(f);
  put(f, (struct sock_filter)BPF_JUMP(BPF_JMP | BPF_JEQ | BPF_K, (__u32)nr, 0, 4));
  put(f, (struct sock_filter)BPF_STMT(BPF_LD | BPF_W | BPF_ABS, ARG_LO(k)));
  put(f, (struct sock_filter)BPF_JUMP(BPF_JMP | BPF_JEQ | BPF_K, a, 2, 0));
  put(f, (struct sock_filter)BPF_JUMP(BPF_JMP | BPF_JEQ | BPF_K, b, 1, 0));
  put(f, (struct sock_filter)BPF_STMT(BPF_RET | BPF_K, DENY));
}

/* Calls no reader needs, refused whatever their arguments. */
static const long denied_g[] = {
    /* the network, and every other socket */
    SYS_socket, SYS_socketpair, SYS_connect, SYS_bind, SYS_listen, SYS_accept, SYS_accept4,
    SYS_sendto, SYS_sendmsg, SYS_sendmmsg, SYS_recvfrom, SYS_recvmsg, SYS_recvmmsg,
    /* programs */
    SYS_execve, SYS_execveat,
    /* other processes' memory and namespaces */
    SYS_process_vm_readv, SYS_process_vm_writev, SYS_kcmp, SYS_unshare, SYS_setns,
    SYS_pidfd_open, SYS_pidfd_getfd, SYS_pidfd_send_signal,
    /* files: made, removed, renamed, linked, changed */
    SYS_openat2, SYS_truncate, SYS_unlinkat, SYS_renameat2, SYS_linkat, SYS_symlinkat,
    SYS_mkdirat, SYS_mknodat, SYS_fchmod, SYS_fchmodat, SYS_fchown, SYS_fchownat,
    SYS_utimensat, SYS_setxattr, SYS_lsetxattr, SYS_fsetxattr, SYS_removexattr,
    SYS_lremovexattr, SYS_fremovexattr, SYS_name_to_handle_at, SYS_open_by_handle_at,
    SYS_pwrite64, SYS_pwritev, SYS_pwritev2, SYS_sendfile, SYS_splice, SYS_tee, SYS_vmsplice,
    SYS_copy_file_range, SYS_fallocate,
#ifdef SYS_open
    SYS_creat, SYS_unlink, SYS_rename, SYS_renameat, SYS_link, SYS_symlink, SYS_mkdir,
    SYS_rmdir, SYS_mknod, SYS_chmod, SYS_chown, SYS_lchown, SYS_utime, SYS_utimes,
    SYS_futimesat,
#endif
    /* the system */
    SYS_mount, SYS_umount2, SYS_pivot_root, SYS_chroot, SYS_swapon, SYS_swapoff, SYS_reboot,
    SYS_kexec_load, SYS_init_module, SYS_finit_module, SYS_delete_module, SYS_acct,
    SYS_quotactl, SYS_syslog, SYS_fanotify_init, SYS_bpf, SYS_perf_event_open,
    SYS_userfaultfd, SYS_io_uring_setup, SYS_io_uring_enter, SYS_io_uring_register,
    SYS_keyctl, SYS_add_key, SYS_request_key, SYS_personality,
#ifdef SYS_iopl
    SYS_iopl, SYS_ioperm,
#endif
#ifndef CONFINE_ASAN
    /* new processes and threads, and tracing: LeakSanitizer's tracer
    ** needs them in the ASan build */
    SYS_clone, SYS_clone3, SYS_ptrace,
#ifdef SYS_fork
    SYS_fork, SYS_vfork,
#endif
#endif
};

static void build(filter *f, __u32 self) {
  put(f, (struct sock_filter)BPF_STMT(BPF_LD | BPF_W | BPF_ABS, offsetof(struct seccomp_data, arch)));
  put(f, (struct sock_filter)BPF_JUMP(BPF_JMP | BPF_JEQ | BPF_K, CONFINE_ARCH, 1, 0));
  put(f, (struct sock_filter)BPF_STMT(BPF_RET | BPF_K, SECCOMP_RET_KILL_PROCESS));
  load_nr(f);
#ifdef __x86_64__
  /* the x32 calls: another table of numbers, not checked below */
  put(f, (struct sock_filter)BPF_JUMP(BPF_JMP | BPF_JGE | BPF_K, 0x40000000u, 0, 1));
  put(f, (struct sock_filter)BPF_STMT(BPF_RET | BPF_K, DENY));
#endif
  for (size_t i = 0; i < sizeof denied_g / sizeof denied_g[0]; i++) deny_nr(f, denied_g[i]);
  /* O_TMPFILE holds O_DIRECTORY's bit too: only its own bit, or every
  ** directory open would be refused */
  const __u32 writing = O_WRONLY | O_RDWR | O_CREAT | O_TRUNC | O_APPEND |
                        (O_TMPFILE & ~O_DIRECTORY);
  deny_nr_if_bits(f, SYS_openat, 2, writing);
#ifdef SYS_open
  deny_nr_if_bits(f, SYS_open, 1, writing);
#endif
  deny_nr_unless_arg(f, SYS_write, 0, 1, 2);
  deny_nr_unless_arg(f, SYS_writev, 0, 1, 2);
#ifndef CONFINE_ASAN
  /* signals: to itself only (abort() raises SIGABRT with tgkill) */
  deny_nr_unless_arg(f, SYS_kill, 0, self, self);
  deny_nr_unless_arg(f, SYS_tkill, 0, self, self);
  deny_nr_unless_arg(f, SYS_tgkill, 0, self, self);
  deny_nr_unless_arg(f, SYS_rt_sigqueueinfo, 0, self, self);
  deny_nr_unless_arg(f, SYS_rt_tgsigqueueinfo, 0, self, self);
#else
  (void)self;
#endif
  put(f, (struct sock_filter)BPF_STMT(BPF_RET | BPF_K, SECCOMP_RET_ALLOW));
}

static int apply_seccomp(cr_error *err) {
#ifndef CONFINE_ARCH
  return cr_error_set(err, CR_EIO, NULL, "no seccomp filter for this architecture"), -1;
#else
  static filter f; /* 4 KiB: off the stack */
  memset(&f, 0, sizeof f);
  build(&f, (__u32)getpid());
  if (f.full) return cr_error_set(err, CR_EINTERNAL, NULL, "seccomp filter too long"), -1;
  struct sock_fprog prog = {.len = f.n, .filter = f.ins};
  /* no_new_privs is set: sandbox_confine did so first */
  if (syscall(SYS_seccomp, SECCOMP_SET_MODE_FILTER, SECCOMP_FILTER_FLAG_TSYNC, &prog) != 0)
    return cr_error_set(err, CR_EIO, NULL, "seccomp: %s", strerror(errno)), -1;
  return 0;
#endif
}

int sandbox_confine(const char *readable, sandbox_confinement *out, cr_error *err) {
  memset(out, 0, sizeof *out);
  /* Landlock first: its own calls are not on the filter's list, but an
  ** order that never depends on that is simpler to trust. */
  if (prctl(PR_SET_NO_NEW_PRIVS, 1, 0, 0, 0) < 0)
    return cr_error_set(err, CR_EIO, NULL, "no_new_privs: %s", strerror(errno)), -1;
  int abi = apply_landlock(readable, err);
  if (abi < 0) return -1;
  out->landlock_abi = abi;
  if (apply_seccomp(err) < 0) return -1;
  out->seccomp = 1;
  return 0;
}
