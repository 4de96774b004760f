"""Amaranth gateware of the accelerator: the RRT core's blocks, the write networks, the tops."""

#: The clock the accelerators are designed and measured for: the Zynq PS's FCLK_CLK0 on the
#: Zedboard (100 MHz). Times at it (``cycles / CLOCK_HZ``), the testbenches' clock, the power
#: estimate's default and the PS's block design take it from here.
CLOCK_HZ = 100_000_000
#: Its period in whole nanoseconds (the simulators' clock).
CLOCK_PERIOD_NS = 1_000_000_000 // CLOCK_HZ
