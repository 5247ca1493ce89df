// rcnav command line (placeholder until the toolbox verbs land).
#include <cstdio>
int main() { std::puts("rcnav"); return 0; }
