/*
** job_events: feeds the event hub (events.h) with the store's job changes.
*/
#ifndef CREEPD_JOB_EVENTS_H
#define CREEPD_JOB_EVENTS_H

void job_events_start(void);
void job_events_stop(void);

#endif
