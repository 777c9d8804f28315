/*
** gc: `creepd gc`, the report and reclaim of orphaned files in the data
** directory (docs/daemon.md, "Retention"): result directories no live job
** owns, packing files no packing row names, and what DATA/trash still
** holds.  It runs beside a daemon (it reads the store, and leaves every
** "*.tmp.*" name to the daemon, which removes its own at start).
*/
#ifndef CREEPD_GC_H
#define CREEPD_GC_H

/* argv[0] is "gc"; the exit status. */
int gc_main(int argc, char **argv);

#endif
