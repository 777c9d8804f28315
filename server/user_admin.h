/*
** user_admin: the administration of users outside the API: the
** `creepd user ...` command, and the admin a first start makes.
*/
#ifndef CREEPD_USER_ADMIN_H
#define CREEPD_USER_ADMIN_H

/* `creepd user add NAME [--admin] | list | revoke NAME | token NAME`, with
** [--data-dir DIR] [--config FILE]; argv[0] is "user".  The exit status. */
int user_admin_main(int argc, char **argv);

/* At start, with the store open: if there is no user at all, makes the
** admin "admin" and writes its token to DATA_DIR/admin.token (mode 0600);
** then gives ownerless rows to the first admin.  0, or -1 on an error
** (logged). */
int user_admin_bootstrap(const char *data_dir);

#endif
