/*
** file_tree: remove a directory and everything below it.  Work
** directories of runs (an angle's LAMMPS files, a job's checkpoint, a
** private Open MPI session directory) are trees that the engine and the
** server both clear; one walk serves them all.
*/
#ifndef CR_FILE_TREE_H
#define CR_FILE_TREE_H

/* 0 when dir is gone afterwards (also when it never existed); -1 with
** errno set otherwise.  Links are removed, never followed. */
int cr_remove_tree(const char *dir);

#endif
