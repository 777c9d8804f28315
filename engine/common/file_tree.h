/*
** file_tree: remove a directory and everything below it, or measure it.  Work
** directories of runs (an angle's LAMMPS files, a job's checkpoint, a
** private Open MPI session directory) are trees that the engine and the
** server both clear; one walk serves them all.
*/
#ifndef CR_FILE_TREE_H
#define CR_FILE_TREE_H

/* 0 when dir is gone afterwards (also when it never existed); -1 with
** errno set otherwise.  Links are removed, never followed. */
int cr_remove_tree(const char *dir);
/* The sizes of the regular files under dir, summed (links not followed);
** 0 when dir does not exist, -1 with errno set on an error. */
long long cr_tree_bytes(const char *dir);

#endif
