description: café
