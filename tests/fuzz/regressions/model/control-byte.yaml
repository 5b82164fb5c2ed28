name: ab
