/*
** token: which bearer token creepctl sends: --token, else $CREEPD_TOKEN,
** else the file ~/.config/creepd/token, which is refused when its group or
** others may read it (a token is a password).  No token at all is not an
** error here: the daemon answers 401 and creepctl says so.
*/
#ifndef CTL_TOKEN_H
#define CTL_TOKEN_H

#include <stddef.h>

/* Fills out (size n) with the token, "" when there is none; 0, or -1 with
** a one-line reason in err (the file is unreadable or too open). */
int ctl_token_find(const char *option, const char *env, const char *home,
                   char *out, size_t n, char *err, size_t errn);

#endif
