/*
** fuzz_file: what the packing harnesses share: the one temporary file of a
** fuzzing process, for readers that take a path (removed at exit), and the
** check after a read.
*/
#ifndef CR_FUZZ_FILE_H
#define CR_FUZZ_FILE_H

#include <stddef.h>
#include <stdint.h>

#include "dem.h"

/* Writes data to the process's temporary file; its path, or NULL. */
const char *fuzz_file_write(const uint8_t *data, size_t size);

/* After a reader's rc: a packing read is put through the upload's checker
** and freed; a refusal must say why (abort otherwise). */
void fuzz_check_packing(int rc, dem_state *s, const cr_error *err);

#endif
