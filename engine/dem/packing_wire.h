/*
** packing_wire: a packing, or the refusal of one, as a flat binary stream
** that a process can read without a parser of any file format.
**
** The HDF5 upload reader runs in a child (server/packing_sandbox.c); the
** library it runs there may be subverted by the file it reads, so its
** answer to the daemon must be something the daemon checks completely with
** a few lines of code, never an HDF5 file the daemon would parse.  Format
** version 1, every number little-endian:
**
**   magic "creepdPW" (8 bytes), u32 version (1), u32 answer (1 packing,
**   2 refusal)
**   packing: u32 side_walls (dem_walls_kind), u32 zero, i64 n_grains,
**     f64 box lo x y z, f64 box hi x y z, f64 declared r_min_m, r_max_m
**     (0 0: none declared); then 16 columns of n_grains values each:
**     i64 id, i64 type, f64 radius, f64 mass, f64 x, y, z, i64 ix, iy, iz,
**     f64 vx, vy, vz, wx, wy, wz
**   refusal: i32 code (cr_code), u32 out_of_memory (0 or 1), u32 field
**     length, u32 message length, then the field and the message bytes
**     (printable ASCII or UTF-8 text, no NUL, shorter than cr_error's)
**
** The stream ends there: the reader refuses a short one, a longer one, a
** size beyond its limits (checked against the header before anything is
** allocated), a non-finite number and an integer beyond its column's
** range.  The physical rules are dem_packing_check's, which the reader's
** caller runs.
*/
#ifndef CR_PACKING_WIRE_H
#define CR_PACKING_WIRE_H

#include <stddef.h>
#include <stdint.h>
#include <stdio.h>

#include "dem.h"

#define DEM_WIRE_VERSION 1
#define DEM_WIRE_PACKING_HEAD_BYTES 96
#define DEM_WIRE_GRAIN_BYTES 128 /* 16 columns of 8 bytes */

typedef enum { DEM_WIRE_NONE = 0, DEM_WIRE_PACKING = 1, DEM_WIRE_REFUSAL = 2 } dem_wire_kind;

/* What a stream said: a packing (state, walls and the declared radius
** range in rules) or a refusal (its error, and whether the child ran out
** of memory). */
typedef struct dem_wire_answer {
  dem_wire_kind kind;
  dem_state state;
  dem_walls_kind walls;
  dem_packing_rules rules;
  cr_error refusal;
  int out_of_memory;
} dem_wire_answer;

/* The bytes of a packing stream of n grains; SIZE_MAX beyond what a size_t
** holds. */
size_t dem_wire_packing_bytes(long long n_grains);

/* Writers (the child's side): 0, or -1 when f fails (errno). */
int dem_wire_write_packing(FILE *f, const dem_state *s, dem_walls_kind walls,
                           const dem_packing_rules *declared);
int dem_wire_write_refusal(FILE *f, const cr_error *refusal, int out_of_memory);

/* An incremental reader (the parent's side, fed as the pipe gives bytes):
** init with the most bytes and grains it may accept, feed every chunk,
** then finish, which checks that the stream ended where it must.  feed
** and finish return 0, or -1 with *err (CR_EINVAL, no field: what was
** wrong with the stream; CR_ENOMEM).  After a successful finish the answer
** is the caller's (dem_wire_answer_free); dem_wire_reader_free releases
** whatever a failed or abandoned stream allocated. */
typedef struct dem_wire_reader {
  size_t max_bytes;
  long long max_grains;
  unsigned char head[DEM_WIRE_PACKING_HEAD_BYTES];
  size_t head_len, head_need;
  size_t got, expected; /* bytes so far; the whole stream's once known */
  unsigned char word[8];
  unsigned word_len;
  size_t column, index;       /* the next value of a packing */
  long long *col_ll;          /* that column's array, by its type */
  int *col_i;
  double *col_d;
  char text[1024];            /* a refusal's field and message */
  size_t field_len, text_len;
  int failed;
  dem_wire_answer ans;
} dem_wire_reader;

void dem_wire_reader_init(dem_wire_reader *r, size_t max_bytes, long long max_grains);
int dem_wire_reader_feed(dem_wire_reader *r, const void *data, size_t n, cr_error *err);
int dem_wire_reader_finish(dem_wire_reader *r, dem_wire_answer *out, cr_error *err);
void dem_wire_reader_free(dem_wire_reader *r);
void dem_wire_answer_free(dem_wire_answer *a);

#endif
