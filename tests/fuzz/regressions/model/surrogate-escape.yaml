name: "\ud800"
links: [{}]
