/*
** timeutil: the clocks creepd uses.  Wall time (ms since the Unix epoch, UTC)
** for stored timestamps; the monotonic clock for durations and throttling.
*/
#ifndef CREEPD_TIMEUTIL_H
#define CREEPD_TIMEUTIL_H

#include <stdint.h>

int64_t time_now_ms(void);      /* wall clock, ms since epoch */
double time_mono_s(void);       /* monotonic seconds */
/* "2024-05-01T12:34:56.789Z"; out must hold 32 bytes. */
void time_format_rfc3339(int64_t ms, char out[32]);
/* The reverse, for query parameters: "YYYY-MM-DDTHH:MM:SS[.f{1,3}]Z" (UTC
** only, the form the API prints) into ms; 0, or -1 if s is not one. */
int time_parse_rfc3339(const char *s, int64_t *ms);

#endif
