# Tests of the tools and of the hub as a whole (plugin tests live beside each plugin).
