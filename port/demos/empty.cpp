// SPDX-License-Identifier: MIT
// empty.cpp: the size-report baseline. It links the start-up code and chatrl::port but prints nothing, so
// every other program's text/data/bss minus this one's is what its own components cost (bench/mcu/size-report).
int main() { return 0; }
