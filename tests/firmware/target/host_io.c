/* The harness' output on the host: stdout. */
#include <stdio.h>

void harness_write(const char *s);
void harness_write(const char *s) { fputs(s, stdout); }
