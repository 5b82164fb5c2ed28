#set sim.period=,
name: t
