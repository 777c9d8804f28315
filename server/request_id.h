/*
** request_id: the id of one HTTP request (`X-Request-Id`), echoed in its
** answer, in the daemon's log lines about it and in the audit table, and
** kept with a job it created so that the job's own log lines carry it too.
** A client's id is used when it is 1 to 64 of [A-Za-z0-9._:-] (what a log
** line can hold without quoting); any other, or none, is replaced by 32
** random hex digits.
*/
#ifndef CREEPD_REQUEST_ID_H
#define CREEPD_REQUEST_ID_H

#define REQUEST_ID_MAX 64

/* 1 if s may be used as a request id. */
int request_id_valid(const char *s);
/* The client's id if valid, else a new one, into out. */
void request_id_pick(const char *given, char out[REQUEST_ID_MAX + 1]);

#endif
