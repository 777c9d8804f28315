/*
** peer_auth: the caller on the local socket (`--socket PATH`;
** docs/daemon.md, "Local socket"): the Unix user the kernel reports for
** the connection (SO_PEERCRED), mapped to the creepd user of the same
** name, made on first use when socket_auto_users = 1.  Identity comes from
** the kernel: an Authorization header on the socket is not read.  A chunked
** request reaches libmicrohttpd through the gate's socketpair: its caller
** is the client whose credentials the relay kept.
*/
#ifndef CREEPD_PEER_AUTH_H
#define CREEPD_PEER_AUTH_H

#include "auth.h"

/* Whether unknown Unix users become creepd users on first use. */
void peer_auth_init(int auto_users);
/* The creepd user of the peer of connected socket fd: AUTH_OK with *out,
** AUTH_BAD (no such user, a revoked one, a name that is not a user name),
** AUTH_ERROR. */
auth_result peer_auth_resolve(int fd, user_info *out);
/* Listens on a Unix socket at path (mode 0666; a stale socket there is
** replaced, any other file refused): the fd, or -1 (logged). */
int peer_listen(const char *path);

#endif
