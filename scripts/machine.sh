#!/bin/sh
# Prints the machine a benchmark ran on.
echo "machine: $(uname -srm); $(nproc) cores; $(grep -m1 'model name' /proc/cpuinfo | cut -d: -f2 | sed 's/^ //'); $(free -g | awk '/Mem:/{print $2}') GiB; $(cc --version | head -1)"
