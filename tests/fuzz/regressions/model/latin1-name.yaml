name: café
links: []
