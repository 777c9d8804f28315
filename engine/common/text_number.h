/*
** text_number: numbers read from the fields of a line of text, checked.
**
** The text readers (LAMMPS data files, the upload's precheck) once used
** sscanf("%d"), whose behaviour is undefined when the number does not fit
** (an image flag of 99999999999 in an uploaded file).  These read one
** whitespace-separated field with strtoll / strtod, refuse what is not a
** number or not the whole field, and check an integer against a range, so
** that the caller can say which field of which line broke which rule.
*/
#ifndef CR_TEXT_NUMBER_H
#define CR_TEXT_NUMBER_H

typedef enum {
  CR_TEXT_OK = 0,
  CR_TEXT_NONE,      /* no field left on the line */
  CR_TEXT_NOT_NUMBER,
  CR_TEXT_RANGE      /* an integer outside [lo, hi], or beyond 64 bits */
} cr_text_status;

/* The next field of *p as an integer in [lo, hi]; *p moves past it. */
cr_text_status cr_text_ll(const char **p, long long lo, long long hi, long long *out);
/* The next field of *p as a double (finite or not: the caller's rules
** decide; a magnitude beyond a double reads as +-inf). */
cr_text_status cr_text_double(const char **p, double *out);
/* Whether the rest of *p holds no field. */
int cr_text_end(const char *p);

#endif
