# realtime: what a 1 kHz loop on Linux needs (robot/realtime.hpp): the monotonic clock, absolute sleeps,
# mlockall and SCHED_FIFO when permitted, the heap faulted in before a run.
solo_add_layer(realtime SOURCES src/realtime.cpp PUBLIC Threads::Threads)
