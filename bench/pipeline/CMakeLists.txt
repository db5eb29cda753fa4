# bench/pipeline: the stages tied together for 'reproduce' and 'bench'.
